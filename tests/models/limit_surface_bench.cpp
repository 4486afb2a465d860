// Google Benchmark for the models layer (issue targets: lambda(k, beta) to 1e-9 in at most
// 5 us a call; a 256-point rectangle curve to 1e-8 in at most 2 ms). The baseline in the same
// run is the disc's closed-form pitch (a few lgamma calls), so the ratios can be compared
// across noisy machines.
#include <benchmark/benchmark.h>

#include <limits>

#include "softfinger/models/integrated_limit_surface.hpp"
#include "softfinger/models/limit_surface.hpp"
#include "softfinger/models/pitch_table.hpp"

namespace {

using softfinger::models::CorAxis;
using softfinger::models::LimitSurface;

void BM_baseline_disc_pitch_closed_form(benchmark::State& state) {
  double k = 2.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(softfinger::models::disc_pitch_closed_form(k));
    k = k == 2.0 ? 2.0000001 : 2.0;  // defeat caching of a constant argument
  }
}
BENCHMARK(BM_baseline_disc_pitch_closed_form);

// lambda(k, beta) at tolerance 1e-9, k and beta varied every call over the ranges in use.
void BM_rectangle_pitch(benchmark::State& state) {
  const double ks[] = {1.0, 2.0, 3.0, 4.0, 50.0};
  const double betas[] = {0.5, 1.0, 2.0, 5.0, 10.0};
  int i = 0;
  for (auto _ : state) {
    const double k = ks[i % 5];
    const double beta = betas[(i / 5) % 5];
    benchmark::DoNotOptimize(softfinger::models::rectangle_pitch(k, beta, {1e-9, 8}));
    ++i;
  }
}
BENCHMARK(BM_rectangle_pitch)->Unit(benchmark::kMicrosecond);

void BM_disc_pitch(benchmark::State& state) {
  const double ks[] = {1.0, 2.0, 3.0, 4.0, 50.0};
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(softfinger::models::disc_pitch(ks[i++ % 5], {1e-9, 8}));
}
BENCHMARK(BM_disc_pitch)->Unit(benchmark::kMicrosecond);

// The whole 256-point boundary curve (COR along x) at tolerance 1e-8.
void BM_rectangle_curve_256(benchmark::State& state) {
  const double k = static_cast<double>(state.range(0));
  const LimitSurface surface = LimitSurface::rectangle(k, 1.0, {1e-8, 8});
  for (auto _ : state) benchmark::DoNotOptimize(surface.curve(CorAxis::x, 256));
}
BENCHMARK(BM_rectangle_curve_256)->Arg(2)->Arg(4)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_rectangle_curve_256_across(benchmark::State& state) {
  const LimitSurface surface = LimitSurface::rectangle(2.0, 2.0, {1e-8, 8});
  for (auto _ : state) benchmark::DoNotOptimize(surface.curve(CorAxis::y, 256));
}
BENCHMARK(BM_rectangle_curve_256_across)->Unit(benchmark::kMillisecond);

void BM_disc_curve_256(benchmark::State& state) {
  const LimitSurface surface = LimitSurface::disc(2.0, {1e-8, 8});
  for (auto _ : state) benchmark::DoNotOptimize(surface.curve(CorAxis::x, 256));
}
BENCHMARK(BM_disc_curve_256)->Unit(benchmark::kMillisecond);


// The integrated limit surface's table for one fingertip (target: built in at most 50 ms), against
// the pitch table of the same k built in the same run (193 integrations of lambda).
void BM_pitch_table_build(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(softfinger::models::PitchTable(2.0));
}
BENCHMARK(BM_pitch_table_build)->Unit(benchmark::kMillisecond);

// k given as 10 k (0: k = inf): the profiles with a closed form (k = 1, 2, inf) and general ones,
// whose every evaluation costs four transcendental calls.
void BM_integrated_limit_surface_build(benchmark::State& state) {
  const auto shape = state.range(0) == 0 ? softfinger::models::FingertipShape::hemicylinder
                                         : softfinger::models::FingertipShape::hemisphere;
  const double k = state.range(1) == 0 ? std::numeric_limits<double>::infinity() : 0.1 * double(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(softfinger::models::IntegratedLimitSurface(shape, k));
}
BENCHMARK(BM_integrated_limit_surface_build)
    ->ArgNames({"disc", "k10"})
    ->Args({0, 10})
    ->Args({0, 15})
    ->Args({0, 20})
    ->Args({0, 30})
    ->Args({0, 0})  // k = inf
    ->Args({1, 15})
    ->Args({1, 20})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
