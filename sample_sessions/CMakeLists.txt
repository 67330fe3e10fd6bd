# The sample sessions' frames are generated from committed recipes (see synth).
