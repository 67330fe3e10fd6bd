# Accuracy evaluations on real data (leave-one-person-out on ../shared/data): programs that
# print tables for docs/, never run by ctest.
add_executable(evaluate_self_loops evaluate_self_loops.cpp)
target_link_libraries(evaluate_self_loops PRIVATE segue_analysis)
segue_target_warnings(evaluate_self_loops)
add_executable(evaluate_recognition evaluate_recognition.cpp)
target_link_libraries(evaluate_recognition PRIVATE segue_analysis segue_animation OpenMP::OpenMP_CXX)
segue_target_warnings(evaluate_recognition)
add_executable(evaluate_fitting evaluate_fitting.cpp)
target_link_libraries(evaluate_fitting PRIVATE segue_fitting segue_cloud segue_session)
segue_target_warnings(evaluate_fitting)
