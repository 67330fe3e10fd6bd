segue_add_module(animation
  SOURCES Animator.cpp BvhReader.cpp BvhWriter.cpp Clip.cpp ClipSimilarity.cpp
          TransitionLab.cpp TransitionMetrics.cpp TransitionPolicy.cpp TransitionScript.cpp
          GestureResponse.cpp GltfWriter.cpp
  DEPENDS capture skeleton analysis
  PRIVATE_LIBS nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX TinyGLTF::TinyGLTF)
