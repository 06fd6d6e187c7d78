// Zero allocations in the bridge cycle, over full Chapter 6 scenarios.
//
// How allocations are caught: this executable is linked with
//   -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free
// so that every reference to malloc/calloc/realloc/free from an object file
// or static library linked INTO this executable -- the test objects, Catch2,
// detune_plant and the firmware library detune_firmware.a -- is bound to the
// __wrap_* counters below, which forward to the real functions
// (__real_*). A call made inside a shared library (libstdc++.so, libm.so,
// libc.so itself) is not redirected by --wrap; the firmware links no shared
// library but libm, whose functions do not allocate. C++ allocations go
// through operator new, which libstdc++.so implements with its own malloc
// call (not wrapped), so the global operator new/delete are replaced here
// too and counted the same way; that covers the C++ plant as well.
//
// The counters are armed from the first dtn_bridge_step on: `in_bridge`
// counts only inside dtn_bridge_step calls, `in_loop` everything from then to
// the end of the run (plant, sensors, this harness). Init may allocate (it
// does not); the cycle must not.
#include <catch2/catch.hpp>

#include <cmath>

#include <cstddef>
#include <cstdlib>
#include <new>

#include "closed_loop.hpp"

namespace {
struct Counters {
    bool armed_loop = false, armed_bridge = false;
    long in_loop = 0, in_bridge = 0;
    void hit() {
        if (armed_loop) ++in_loop;
        if (armed_bridge) ++in_bridge;
    }
};
Counters g_alloc;
}  // namespace

extern "C" {
void* dtn_test_alloc_probe(std::size_t n);  // alloc_probe.c, a static C library like the firmware
void dtn_test_free_probe(void* p);

void* __real_malloc(std::size_t n);
void* __real_calloc(std::size_t n, std::size_t size);
void* __real_realloc(void* p, std::size_t n);
void __real_free(void* p);

void* __wrap_malloc(std::size_t n) {
    g_alloc.hit();
    return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t size) {
    g_alloc.hit();
    return __real_calloc(n, size);
}
void* __wrap_realloc(void* p, std::size_t n) {
    g_alloc.hit();
    return __real_realloc(p, n);
}
void __wrap_free(void* p) {
    if (p != nullptr) g_alloc.hit();  // a free is as forbidden as an allocation
    __real_free(p);
}
}

void* operator new(std::size_t n) {
    g_alloc.hit();
    if (void* p = __real_malloc(n == 0 ? 1 : n)) return p;
    throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
    return operator new(n);
}
void operator delete(void* p) noexcept {
    if (p != nullptr) g_alloc.hit();
    __real_free(p);
}
void operator delete[](void* p) noexcept {
    operator delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
    operator delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    operator delete(p);
}

using detune::embedded_test::all_scenarios;
using detune::embedded_test::ClosedLoop;

TEST_CASE("embedded: the allocation counters see malloc, calloc, realloc, free and new", "[embedded]") {
    g_alloc = Counters{};
    g_alloc.armed_bridge = true;
    void* volatile p = std::malloc(16);
    p = std::realloc(p, 32);
    std::free(p);
    void* volatile q = std::calloc(4, 4);
    std::free(q);
    int* volatile r = new int(3);
    delete r;
    g_alloc.armed_bridge = false;
    CHECK(g_alloc.in_bridge == 7);  // malloc, realloc, free, calloc, free, new, delete
}

TEST_CASE("embedded: the allocation counters see malloc and free called from a static C library", "[embedded]") {
    g_alloc = Counters{};
    g_alloc.armed_bridge = true;
    dtn_test_free_probe(dtn_test_alloc_probe(8));
    g_alloc.armed_bridge = false;
    CHECK(g_alloc.in_bridge == 2);
}

TEST_CASE("embedded: no allocation from the first dtn_bridge_step on, Chapter 6 and 7 scenarios (every law, 10 Hz)",
          "[embedded]") {
    for (const auto& sc : all_scenarios()) {
        INFO(sc.name);
        g_alloc = Counters{};
        long cycles = 0;
        long active_cycles = 0;
        {
            ClosedLoop loop(sc);  // construction and dtn_bridge_init: not counted
            loop.run(
                [&](const detune::embedded_test::Cycle& c) {
                    ++cycles;
                    if (c.command->mode == DTN_MODE_ACTIVE) ++active_cycles;
                },
                [&](bool before) {
                    g_alloc.armed_loop = true;  // from the first step on, to the end of the run
                    g_alloc.armed_bridge = before;
                });
            g_alloc.armed_loop = false;
        }
        // At 10 Hz: cycles at t = 0, 0.1, ..., duration.
        CHECK(cycles == std::lround(sc.duration * 10.0) + 1);
        // The detuning ran (the scenario is not a monitor-only run).
        CHECK(active_cycles > 0);
        CHECK(g_alloc.in_bridge == 0);
        CHECK(g_alloc.in_loop == 0);
    }
}
