#pragma once
#include <string>
#include <vector>

namespace slosh::cli {

struct BenchOptions {
    std::string what = "grid";
    std::vector<int> sizes{128, 256, 512, 1024};
    int steps = 20;             // measured steps per size (after warm-up)
    std::string out = "bench-grid.json";
    std::string device;
    bool cpu = true;            // also time the single-thread CPU solver
    int cpu_max_size = 1024;    // CPU baseline above this size is skipped (time)
    bool overwrite = false;
    // `bench sph`
    std::vector<int> particles{4096, 16384, 65536, 262144};   // approximate particle counts per size
    int cpu_max_particles = 262144;                   // CPU baseline above this is skipped (time)
};

int run_bench(const BenchOptions& options);
int run_bench_sph(const BenchOptions& options);   // apps/slosh/bench_sph.cpp

// True when SLOSH_VALIDATION is set to a non-empty value other than "0".
bool validation_from_env();

}  // namespace slosh::cli
