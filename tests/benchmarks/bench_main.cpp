// cddr_bench: Google Benchmark binary. Timing goals live here, never in
// ctest (the machine is shared and noisy). Run: ./build/cddr_bench
// --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

BENCHMARK_MAIN();
