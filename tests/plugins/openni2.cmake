# Runs OpenNI2's Dummy device: the test program ends with _exit (no OpenNI::shutdown, which can
# hang on that driver) and has a watchdog, so a stuck driver fails the test instead of CI.
segue_add_test(openni2_test SOURCES OpenNi2Test.cpp LIBS segue_openni2_formats LABELS io)
