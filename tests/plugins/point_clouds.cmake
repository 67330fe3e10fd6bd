segue_add_test(point_clouds_test SOURCES PointCloudsTest.cpp
  LIBS segue_point_clouds_formats LABELS io)
