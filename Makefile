# Two commands do everything on a fresh Debian machine (as root):
#   make demo   set up, build, run the default scenario into out/demo/ (log, summary, figures)
#   make test   set up, build, run the whole test suite through ctest
BUILD ?= build
JOBS ?= $(shell nproc)
VENV := .venv
LCM_DIR = $(shell $(VENV)/bin/python -c 'import lcm, os; print(os.path.join(os.path.dirname(os.path.dirname(lcm.__file__)), "lib", "lcm", "cmake"))')

.PHONY: all setup build test demo golden clean

all: build

setup:
	@bash tools/setup.sh

$(BUILD)/build.ninja: CMakeLists.txt | setup
	cmake -S . -B $(BUILD) -G Ninja -Dlcm_DIR=$(LCM_DIR)

build: setup $(BUILD)/build.ninja
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The default scenario with the bridge's detuning, and once without it for comparison.
demo: build
	$(BUILD)/bin/detune sim sil/scenarios/default.toml --out out/demo
	$(BUILD)/bin/detune sim sil/scenarios/default.toml --set bridge.detuning=none --out out/demo/uncontrolled
	$(VENV)/bin/python -m detune_tools.plot_run out/demo/run.lcmlog --out out/demo --build $(BUILD) \
	    --compare out/demo/uncontrolled/run.lcmlog
	$(VENV)/bin/python -m detune_tools.plot_run out/demo/uncontrolled/run.lcmlog --out out/demo/uncontrolled \
	    --build $(BUILD)

# Regenerate the golden log after a deliberate change of bridge behaviour (commit it with the change).
golden: build
	$(BUILD)/bin/detune sim tests/data/golden.toml --log tests/data/golden.lcmlog --summary $(BUILD)/golden-summary.json

# Every performance figure in one table and out/bench/bench.json (tools/bench.py: plant,
# callgrind instruction counts, LCM lockstep, demo wall time); the README's Performance section
# shows it. Not part of make test (ctest runs only its --smoke mode).
bench: build
	$(VENV)/bin/python -m detune_tools.bench --build $(BUILD) --out out/bench

clean:
	rm -rf $(BUILD) out

# Cortex-M7 cross build of the firmware: size, link-map check, worst-case stack of dtn_bridge_step().
.PHONY: firmware-arm
firmware-arm: setup
	bash firmware/arm/build.sh $(BUILD)/firmware-arm

# The PIL images (firmware/arm/mps2_an500/) built with firmware-arm, run on the emulated
# Cortex-M7: the boot check's report on the terminal (the emulation's exit status its result),
# then the serial-link image against the host's link over its UART, 600 cycles of a rolling ship
# (tests/embedded/pil_link_test.cpp: differences, step instruction counts; docs/pil.md).
.PHONY: pil
pil: firmware-arm $(BUILD)/build.ninja
	qemu-system-arm -M mps2-an500 -nographic -monitor none -semihosting -icount shift=0 \
	  -kernel $(BUILD)/firmware-arm/detune_pil_mps2_an500.elf
	cmake --build $(BUILD) --target pil_link_test -j $(JOBS)
	mkdir -p $(BUILD)/tests/embedded/pil_link
	$(BUILD)/bin/pil_link_test qemu-system-arm $(BUILD)/firmware-arm/detune_pil_link_mps2_an500.elf \
	  $(BUILD)/tests/embedded/pil_link 600

# Full-resolution stability maps (Figures 4.2, 5.5-5.7) and Theorem 6.1 into out/maps/ (README:
# "Sweeps and stability maps", with the run time). Re-running resumes: finished runs are kept.
MAPS_OUT ?= out/maps
MAPS_JOBS ?= 2
.PHONY: maps
maps: build
	$(VENV)/bin/python -m detune_tools.stability_map_amplitude --detune $(BUILD)/bin/detune --build $(BUILD) --jobs $(MAPS_JOBS) \
	    --speeds 0.5:8:16 --amplitudes 0:6:13 --out $(MAPS_OUT)/fig4.2
	$(VENV)/bin/python -m detune_tools.stability_map_heading --detune $(BUILD)/bin/detune --build $(BUILD) --jobs $(MAPS_JOBS) \
	    --speeds 0:8:9 --headings 0:90:10 --out $(MAPS_OUT)/fig5.5
	$(VENV)/bin/python -m detune_tools.stability_map_amplitude --detune $(BUILD)/bin/detune --jobs $(MAPS_JOBS) \
	    --base sil/scenarios/ch6-s1.toml --models timevarying,mathieu --plant-coefficients \
	    --speeds 0.5:9:18 --amplitudes 0:6:13 --out $(MAPS_OUT)/fig4.2-table6.1
	$(VENV)/bin/python -m detune_tools.mathieu_regions --detune $(BUILD)/bin/detune --jobs $(MAPS_JOBS) \
	    --map $(MAPS_OUT)/fig4.2-table6.1/map.csv --out $(MAPS_OUT)/theorem61
