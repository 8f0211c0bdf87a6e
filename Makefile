# wvbi: two commands on a fresh machine.
#   make demo   install what is missing, build, run the default scenario
#   make test   the same set-up, then every test
BUILD    ?= build
PREFIX   ?= /usr/local
SCENARIO ?= scenarios/queensferry-convoy.yaml
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
# Under CI warnings are errors and the unit tests also run with ASan+UBSan.
CMAKE_FLAGS ?= $(if $(CI),-DWVBI_WERROR=ON,)

.PHONY: all deps build demo test validate fuzz bench install clean docs format

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/wvbi check $(SCENARIO)
	$(BUILD)/wvbi modes $(SCENARIO) --out results/demo/modes
	$(BUILD)/wvbi run $(SCENARIO) --records 3 --speed-kmh 60:140:20 --out results/demo
	@echo "demo results in results/demo: summary.csv, vehicles.csv, deck.csv and the plots"
	@echo "  ratios_vs_speed.png (paper Fig. 5), w95.png (Fig. 8), deck_profile.png (Fig. 12a), modes/modes.png"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE validate
ifneq ($(CI),)
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=Debug -DWVBI_SANITIZE=ON $(CMAKE_FLAGS)
	cmake --build $(BUILD)-asan -j $(JOBS)
	cd $(BUILD)-asan && ctest --output-on-failure -L unit -j $(JOBS)
endif

validate: build
	cd $(BUILD) && ctest --output-on-failure -L validate

# make fuzz [FUZZ_SECONDS=600] [FUZZ_SEED=S]: the libFuzzer harnesses of the parsers
# and the CLI mutator for that long (tests/fuzz/README.md); findings in
# $(BUILD)/fuzz/findings. `make test` runs the same for 2 minutes.
FUZZ_SECONDS ?= 600
fuzz: build
	bash tests/fuzz/run.sh $(BUILD) . $(FUZZ_SECONDS) $(if $(FUZZ_SEED),--seed $(FUZZ_SEED),)

# make bench [QUICK=1] [BEFORE=COMMIT]: every benchmark on a Release build of
# the needed targets, docs/performance.md written from them (scripts/bench.sh;
# BEFORE adds the figures of COMMIT built in a worktree under $TMPDIR, e.g.
# BEFORE=aa71ac1, the commit before issue 15). Raw output in $(BUILD)/bench-logs.
bench: deps
	BUILD=$(BUILD) QUICK=$(QUICK) BEFORE=$(BEFORE) JOBS=$(JOBS) bash scripts/bench.sh

# make docs: the generated parts of the docs written from the code (docs/design.md's
# module graph); `make test` fails when they differ (CTest layers).
docs:
	/usr/bin/python3 tests/structure/check_layers.py . --write-doc

# make format: the C and C++ sources rewritten as .clang-format says (clang-format 14);
# `make test` fails on a file that differs (CTest format).
format:
	bash tests/structure/check_format.sh . --apply

# make install PREFIX=P: the program, libwvbi.so, headers, wvbi.pc, the CMake
# package, the data and the Python layer (README, "Install").
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) $(BUILD)-asan
