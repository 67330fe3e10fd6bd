# Person segmentation on real Kinect frames (shared/data, skipped when absent) and synthetic
# stages; the person-cloud cache and point cloud files.
segue_add_test(test_cloud SOURCES PersonSegmenterTest.cpp PersonCloudSequenceTest.cpp
               LIBS segue_cloud LABELS unit io)
# Whole captures: planes found once, implausible frames marked (and how fit accuracy reads them).
segue_add_test(test_capture_segmentation SOURCES CaptureSegmentationTest.cpp
               LIBS segue_cloud segue_analysis LABELS unit)
