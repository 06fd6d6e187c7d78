// Scenario files: every bad input is refused before anything runs, with a
// message naming the file, the key and what is allowed.
#include "scenario/scenario.hpp"
#include "sil_test_util.hpp"

#include <cmath>
#include <string>

using detune::sil::Scenario;
using detune::sil::ScenarioError;

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        Scenario::parse(text, "bad.toml", overrides);
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "";
}
bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}
}  // namespace

TEST_CASE("defaults fill every key and degrees become radians") {
    const Scenario s = Scenario::parse("", "empty.toml");
    CHECK(s.real("plant.dt") == 0.05);
    CHECK(s.string("plant.roll_law") == "timevarying");
    // 180 deg -> pi exactly up to one rounding of the product (1 ulp of pi ~ 4.4e-16).
    CHECK(s.radians("waves.direction_deg") == Approx(M_PI).epsilon(1e-15));
}

TEST_CASE("an unknown key names the file, the line and the keys of its table") {
    const std::string e = error_of("[ship]\nspeed = 5.0\nsped = 4.0\n");
    CHECK(contains(e, "bad.toml:3"));
    CHECK(contains(e, "unknown key 'ship.sped'"));
    CHECK(contains(e, "ship.speed"));
}

TEST_CASE("an unknown section lists the known sections") {
    const std::string e = error_of("[shipp]\nspeed = 5.0\n");
    CHECK(contains(e, "unknown key 'shipp.speed'"));
    CHECK(contains(e, "[bridge]"));
}

TEST_CASE("a wrong type is refused with what was expected") {
    const std::string e = error_of("[ship]\nspeed = \"fast\"\n");
    CHECK(contains(e, "'ship.speed' must be a number, got a string"));
    CHECK(contains(error_of("[run]\nseed = 1.5\n"), "'run.seed' must be an integer"));
}

TEST_CASE("an out-of-range value names the allowed range and unit") {
    const std::string e = error_of("[ship]\nspeed = 40\n");
    CHECK(contains(e, "bad.toml:2"));
    CHECK(contains(e, "'ship.speed' = 40.0 is out of range [0, 15] m/s"));
    CHECK(contains(error_of("[plant]\ndt = 0.0\n"), "(0, 1]"));  // open lower bound
    CHECK(contains(error_of("[plant]\nroll_law = \"linear\"\n"), "is not one of: gm, timevarying, mathieu"));
}

TEST_CASE("a TOML syntax error names the position") {
    CHECK(contains(error_of("[ship\nspeed = 1\n"), "bad.toml:1"));
}

TEST_CASE("rates must divide the plant rate") {
    const std::string e = error_of("[bridge]\nrate_hz = 3.0\n");
    CHECK(contains(e, "'bridge.rate_hz' = 3 Hz must divide the plant rate"));
    CHECK(contains(error_of("[sensors.gnss]\nrate_hz = 7.0\n"), "sensors.gnss.rate_hz"));
    CHECK(contains(error_of("[run]\nduration = 10.01\n"), "whole number of plant.dt steps"));
}

TEST_CASE("what only the 6-DOF plant can do is refused with the reduced one, before anything runs") {
    CHECK(contains(error_of("[bridge]\ncommand = \"generalised_force\"\n"),
                   "bad.toml: bridge.command = \"generalised_force\" needs plant.model = \"6dof\" (the reduced "
                   "model is driven by its propeller and rudder)"));
    CHECK(contains(error_of("[waves]\nkind = \"jonswap\"\n"),
                   "bad.toml: waves.kind = \"jonswap\" needs plant.model = \"6dof\" (the reduced model has one "
                   "regular wave)"));
    CHECK(error_of("[bridge]\ncommand = \"generalised_force\"\n", {"plant.model=6dof"}).empty());
    CHECK(error_of("[waves]\nkind = \"jonswap\"\n", {"plant.model=6dof"}).empty());
}

TEST_CASE("command-line overrides apply, with the same checks as the file") {
    const Scenario s = Scenario::parse("[ship]\nspeed = 5.0\n", "ok.toml",
                                       {"ship.speed=6.5", "bridge.detuning=none", "plant.roll_law=\"gm\""});
    CHECK(s.real("ship.speed") == 6.5);
    CHECK(s.string("bridge.detuning") == "none");
    CHECK(s.string("plant.roll_law") == "gm");
    CHECK(contains(error_of("", {"ship.speed=99"}), "--set ship.speed=99: 'ship.speed' = 99.0 is out of range"));
    CHECK(contains(error_of("", {"ship.sped=1"}), "unknown key 'ship.sped'"));
    CHECK(contains(error_of("", {"ship.speed"}), "expected section.key=value"));
    CHECK(contains(error_of("", {"bridge.detuning=slow"}), "is not one of: none, ramp"));
}

TEST_CASE("the effective scenario re-parses to the same scenario") {
    const Scenario s = Scenario::parse("[ship]\nspeed = 6.67\n[bridge.ramp]\nrate = -3.5778e-4\n", "a.toml");
    const Scenario again = Scenario::parse(s.effective_toml(), "again.toml");
    CHECK(again.effective_toml() == s.effective_toml());
    CHECK(again.hash() == s.hash());
    CHECK(again.real("bridge.ramp.rate") == -3.5778e-4);  // 17 significant digits round-trip a double exactly
    const Scenario other = Scenario::parse("[ship]\nspeed = 6.68\n", "b.toml");
    CHECK(other.hash() != s.hash());
}

TEST_CASE("every shipped scenario loads") {
    for (const char* name : {"default", "ch6-s1", "ch6-s2", "ch6-s3"}) {
        INFO(name);
        const Scenario s = Scenario::load(siltest::scenario_path(name));
        CHECK(s.real("run.duration") == 1000.0);
        CHECK(s.string("bridge.detuning") == "ramp");
    }
    for (const char* name : {"ch8-ekf", "ch9-constant-speed", "ch9-speed-ramp", "ch9-switching"}) {
        INFO(name);
        const Scenario s = Scenario::load(siltest::scenario_path(name));
        CHECK(s.string("bridge.detuning") == "none");
        CHECK(s.string("bridge.estimate_source") != "known");
    }
}
