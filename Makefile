# hakobu: the entry point.  `make help` lists the targets.
# CMake does the building underneath: build/host (RelWithDebInfo), build/asan
# (ASan+UBSan), build/mipsel (the ERS-7's MIPS, cross).

JOBS      ?= $(shell nproc 2>/dev/null || echo 2)
BUILD     ?= build/host
ASAN      ?= build/asan
MIPS      ?= build/mipsel
CMAKE_ARGS ?=
QEMU      := qemu-mipsel -L /usr/mipsel-linux-gnu
export QEMU

.PHONY: .deps-ok all host test unit-test target target-test sanitize demo bench ms ms-image \
        deps fuzz clean help

all: host

## deps: install the Debian packages hakobu needs (idempotent; root or prints the command)
deps:
	@tools/deps.sh

.deps-ok:
	@tools/deps.sh --quiet

$(BUILD)/CMakeCache.txt: | .deps-ok
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(CMAKE_ARGS)

## host: build everything for this machine in build/host (the default)
host: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

## unit-test: host unit and replay tests only (ctest in build/host)
unit-test: host
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

## test: unit and replay tests, the MIPS tests under qemu, and the sanitizer pass
test: .deps-ok
	@tools/run-tests.sh "$(BUILD)" "$(ASAN)" "$(MIPS)" "$(JOBS)"

$(ASAN)/CMakeCache.txt: | .deps-ok
	cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=Debug -DHAKOBU_SANITIZE=ON $(CMAKE_ARGS)

## sanitize: the tests under AddressSanitizer and UndefinedBehaviorSanitizer
sanitize: $(ASAN)/CMakeCache.txt
	cmake --build $(ASAN) -j $(JOBS)
	cd $(ASAN) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS)

$(MIPS)/CMakeCache.txt: | .deps-ok
	cmake -S . -B $(MIPS) -DCMAKE_TOOLCHAIN_FILE=cmake/mipsel-ers7.cmake \
	  -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

## target: cross-build the robot-side libraries and their tests for the ERS-7 (mipsel, R7000 flags)
target: $(MIPS)/CMakeCache.txt
	cmake --build $(MIPS) -j $(JOBS)

## target-test: run the portable tests under qemu-mipsel
target-test: target
	cd $(MIPS) && ctest --output-on-failure -j $(JOBS)

## demo: the simulated ERS-7 models a box, approaches its back and pushes it 40 cm (out/demo/)
demo: host
	$(BUILD)/bin/hakobu demo --out out/demo

## bench: benchmarks; prints tables and writes build/bench/*.json
bench: host target
	@tools/run-bench.sh "$(BUILD)" "$(MIPS)"

## ms: assemble the Memory Stick tree in build/ms (ESSID=.. IP=.. or WLAN=file; SYSTEM=BASIC|WLAN|WCONSOLE)
ms: host
	@tools/make-ms.sh "$(BUILD)" build/ms

## ms-image: a blank 32 MB FAT image like a Sony programming stick (build/ms.img)
ms-image: host
	$(BUILD)/bin/hakobu ms image build/ms.img

## fuzz: run each libFuzzer target for a bounded time (FUZZ_SECONDS, default 60)
fuzz: .deps-ok
	@tools/run-fuzz.sh build/fuzz $${FUZZ_SECONDS:-60}

## clean: remove build output
clean:
	rm -rf build out

## help: this list
help:
	@grep -E '^## ' $(MAKEFILE_LIST) | sed 's/^## /  make /'
