segue_add_benchmark(bench_synth SOURCES SynthBenchmark.cpp LIBS segue_synth)
