// The main of a benchmark program that times per-frame vision: OpenCV single-threaded, so a
// figure is the cost on one core, steadier on a shared machine (and a robot runs other work on
// the other cores). Unrecognized arguments are an error (exit 1).
#pragma once

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

namespace omnisim::bench {

inline int RunSingleThreaded(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace omnisim::bench
