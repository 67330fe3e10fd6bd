segue_add_test(test_animation
  SOURCES AnimatorTest.cpp BvhTest.cpp TransitionLabTest.cpp TransitionPolicyTest.cpp
          TransitionScriptTest.cpp GestureResponseTest.cpp GltfTest.cpp
  LIBS segue_animation TinyGLTF::TinyGLTF)
