# The two set-up commands (README): `make demo` and `make test`. Each installs what
# is missing (scripts/install-deps, apt-get) and builds what is needed.
BUILD ?= build
JOBS ?= 2
DEMO_OUT ?= out/demo
TRADEOFF ?= presets dt stiffness grain_size skin log_interval field_grid kernel_width render_size
TRADEOFF_OUT ?= out/tradeoff

.PHONY: deps build test test-slurm fuzz extremes tradeoff demo lesson bench update-golden validate-lammps clean

deps:
	@./scripts/install-deps

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j$(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS) --timeout 900

# A study on a real one-node Slurm cluster (installs Slurm and munge; needs root). Not part of
# `make test`: it starts daemons.
test-slurm: deps
	BUILD=$(BUILD) ./scripts/test-slurm

# The scene files' libFuzzer target (scripts/fuzz): clang and its sanitizers in build-fuzz/,
# installed when missing; FUZZ_SECONDS of fuzzing, fails on a crash. Not part of `make test`.
FUZZ_SECONDS ?= 180
fuzz:
	FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) ./scripts/fuzz

# The speed/accuracy trade (docs/TRADEOFF.md): every knob's study and its table, chart and
# CSV against the study's first case, in $(TRADEOFF_OUT)/. `make tradeoff TRADEOFF="dt skin"`
# runs some (scenes/studies/tradeoff_<knob>.toml); all of them take ~17 minutes here.
tradeoff: build
	./$(BUILD)/furrow tradeoff $(foreach knob,$(TRADEOFF),scenes/studies/tradeoff_$(knob).toml) -o $(TRADEOFF_OUT) --jobs $(JOBS)

# The extremes suite (tests/app/extremes_test.cc, also in `make test`), its table printed as
# docs/EXTREMES.md has it.
extremes: build
	@rm -f $(BUILD)/extremes.md
	FURROW_EXTREMES_LONG=1 FURROW_EXTREMES_TABLE=$(CURDIR)/$(BUILD)/extremes.md ./$(BUILD)/tests/app_tests --gtest_filter='Extremes/*'
	@echo "| case | set | outcome | measured |"; echo "|---|---|---|---|"; cat $(BUILD)/extremes.md

demo: build
	./$(BUILD)/furrow run scenes/demo.toml -o $(DEMO_OUT) --force
	@echo "demo outputs in $(DEMO_OUT)/ (run.h5, forces.csv, summary.json, frames/, video.mp4)"

# The classroom lesson (scenes/teaching/README.md): A = 30, 45, 60 degrees side by side in
# one video. Builds only the furrow program. `scripts/lesson speeds` for V = 0.02, 0.1, 0.2.
lesson: deps
	BUILD=$(BUILD) JOBS=$(JOBS) ./scripts/lesson angles

bench: build
	./$(BUILD)/furrow bench scenes/paper/A60_V0.10.toml

# furrow against LAMMPS on identical beds (docs/VALIDATION.md): installs Debian's lammps when
# it is missing, runs three paper cases on several seeds with both engines, prints the table.
# Not part of `make test`. SEEDS=N for more or fewer beds.
SEEDS ?= 6
validate-lammps: build
	./scripts/validate-lammps --seeds $(SEEDS)

# Regenerates media/golden/*.png from the current renderer. Never run by CI.
update-golden: build
	FURROW_UPDATE_GOLDEN=1 ./$(BUILD)/tests/render_tests
	FURROW_UPDATE_GOLDEN=1 ./$(BUILD)/tests/app_tests --gtest_filter='RunWiring.*'

clean:
	rm -rf $(BUILD)
