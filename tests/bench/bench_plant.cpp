// Benchmark of the 6-DOF panel plant on the default hull (data/hulls/dtc281.stl):
//  - PanelForce: one k_p evaluation (per-vertex pressure, clipping, integration); counters
//    ns_per_wetted_panel and evals_per_s;
//  - Floor_libm / Floor_kernel: the transcendental functions the evaluation must compute, one
//    cos and one exp per vertex, with std:: and with the vectorised kernels the model uses,
//    expressed per wetted panel of the same evaluation (ns_per_wetted_panel);
//  - RealTime1000s: 1000 s of the ship in head seas (zeta0 2.5 m, lambda 281 m, 7.9 m/s held by
//    the (3.15) PID) with RK4 at dt 0.05 s; counter real_time_factor.
// Run: make bench (medians of 5 repetitions), or build/bin/bench_plant [--benchmark_filter=...].
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "../../plant/src/fast_math.hpp"
#include "detune/plant/angle.hpp"
#include "detune/plant/default_hull.hpp"
#include "detune/plant/rk4.hpp"

using namespace detune::plant;

namespace {

struct Setup {
    Mesh mesh;
    PanelShipParams params;
    std::unique_ptr<PanelShip> ship;
    PanelShip::State x;
    int wetted = 0;
};

Setup* setup() {
    static Setup* s = [] {
        const std::string path = find_default_hull();
        if (path.empty()) return static_cast<Setup*>(nullptr);
        auto* st = new Setup{load_dtc281(path), {}, nullptr, {}, 0};
        st->params = dtc281_params(st->mesh);
        st->ship =
            std::make_unique<PanelShip>(st->mesh, st->params, WaveField::regular(RegularWave::make(2.5, 281.0, kPi)));
        // A representative state: 7.9 m/s, 15 deg roll.
        st->x = st->ship->initial_state(7.9, 0.0, 15.0 * kDegToRad, CommandMode::generalised_force);
        double sum = 0;
        const int n = 200;
        for (int i = 0; i < n; ++i) {
            st->ship->pressure_force(st->x, 0.05 * i);
            sum += st->ship->panels().wetted_panels();
        }
        st->wetted = static_cast<int>(sum / n);
        std::printf("default hull: %d triangles, %d vertices, %d wetted panels on average\n",
                    st->ship->panels().triangle_count(), st->ship->panels().vertex_count(), st->wetted);
        return st;
    }();
    return s;
}

void PanelForce(benchmark::State& state) {
    Setup* s = setup();
    if (!s) {
        state.SkipWithError("data/hulls/dtc281.stl not found (tools/setup.sh makes it)");
        return;
    }
    const Eigen::Vector3d pn = s->x.segment<3>(PanelShip::North);
    const Eigen::Matrix3d R = PanelShip::rotation(s->x);
    double t = 0.0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(s->ship->panels().evaluate(pn, R, t).data());
        t += 0.0125;
    }
    state.counters["evals_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["ns_per_wetted_panel"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * s->wetted, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["wetted_panels"] = s->wetted;
}
BENCHMARK(PanelForce);

// Arguments as the model sees them: a phase and a decay exponent per vertex.
struct Args {
    std::vector<double> th, ex, out;
};
Args* args() {
    static Args* a = [] {
        auto* r = new Args;
        Setup* s = setup();
        const int n = s ? s->ship->panels().vertex_count() : 2500;
        for (int i = 0; i < n; ++i) {
            r->th.push_back(0.4 + 0.0047 * i);
            r->ex.push_back(-0.0224 * (i % 25));
        }
        r->out.assign(n, 0.0);
        return r;
    }();
    return a;
}

// The floor loop, compiled like the model's vertex loops (AVX2 clone where available).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void kernel_floor(int n, const double* __restrict th, const double* __restrict ex,
                  double* __restrict out) {
    for (int i = 0; i < n; ++i) out[i] = detail::fast_cos(th[i]) * detail::fast_exp_nonpositive(ex[i]);
}

template <bool kKernel>
void Floor(benchmark::State& state) {
    Setup* s = setup();
    Args* a = args();
    const int n = static_cast<int>(a->th.size());
    const double* __restrict th = a->th.data();
    const double* __restrict ex = a->ex.data();
    double* __restrict out = a->out.data();
    for (auto _ : state) {
        if (kKernel)
            kernel_floor(n, th, ex, out);
        else
            for (int i = 0; i < n; ++i) out[i] = std::cos(th[i]) * std::exp(ex[i]);
        benchmark::ClobberMemory();
    }
    const int wetted = s ? s->wetted : n;
    state.counters["ns_per_wetted_panel"] = benchmark::Counter(
        static_cast<double>(state.iterations()) * wetted, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
    state.counters["ns_per_vertex"] = benchmark::Counter(static_cast<double>(state.iterations()) * n,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
void Floor_libm(benchmark::State& s) {
    Floor<false>(s);
}
void Floor_kernel(benchmark::State& s) {
    Floor<true>(s);
}
BENCHMARK(Floor_libm);
BENCHMARK(Floor_kernel);

void RealTime1000s(benchmark::State& state) {
    Setup* s = setup();
    if (!s) {
        state.SkipWithError("data/hulls/dtc281.stl not found (tools/setup.sh makes it)");
        return;
    }
    const PanelShip& ship = *s->ship;
    for (auto _ : state) {
        PanelShip::State x = ship.initial_state(7.9, 0.0, 0.5 * kDegToRad, CommandMode::generalised_force);
        SurgeYawPid pid;
        pid.preload_surge(ship.surge_resistance(7.9));
        Rk4<PanelShip> rk;
        const double dt = 0.05;
        for (int i = 0; i < 20000; ++i) {
            const double psi = ship.continuous_heading(x);
            rk.step(ship, x, pid.command(x[PanelShip::U], 7.9, psi, 0.0, x[PanelShip::R]), i * dt, dt);
            pid.step(x[PanelShip::U], 7.9, ship.continuous_heading(x), 0.0, dt);
        }
        benchmark::DoNotOptimize(x.data());
    }
    state.counters["real_time_factor"] =
        benchmark::Counter(1000.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(RealTime1000s)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
