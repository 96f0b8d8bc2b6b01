# The two commands of the README: `make demo` and `make test`. Both install
# missing Debian packages first (scripts/install-deps skips what is present).
JOBS ?= $(shell nproc)
# Sanitizer runs stop at the first finding, with a stack trace (`make test-asan`).
# OpenCV's gphoto2 video backend, probed whenever a VideoCapture fails to
# open, leaks inside libgphoto2/libltdl/libusb from a driver module it has
# already unloaded, so LeakSanitizer cannot even name it for a suppression:
# the sanitizer run leaves that backend out (scripts/lsan.supp holds the rest).
SANITIZER_ENV = OPENCV_VIDEOIO_PRIORITY_GPHOTO2=0 \
                ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0 \
                LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0 \
                UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
# The ASan run covers the modules that parse input or index raw memory, and
# every CLI script (which drives all modules through their parsers); vo,
# robot and exec are numeric and threaded code checked by the release run.
# Building only these keeps a fresh CI run near 30 minutes
# (docs/development.md, "CI").
ASAN_MODULES ?= core epf camera sim eval sec geometry fleet_record
ASAN_LABELS = $(subst $(eval) ,|,$(strip $(ASAN_MODULES) cli))
# Tests left out of the ASan run (ctest -LE regex).
ASAN_EXCLUDE ?= slow|install

.PHONY: all deps build test test-quick test-release test-asan check-format demo bench fuzz \
        format tidy install clean cross-arm64 test-arm64

all: build

deps:
	@scripts/install-deps

build: deps
	@cmake --preset release >/dev/null
	@cmake --build build -j $(JOBS)

# What CI runs (.ci/run): formatting, every test of the release build, then
# the unit and CLI tests again under AddressSanitizer + UBSan.
test: deps
	@scripts/phase check-format scripts/check-format
	@scripts/phase build $(MAKE) --no-print-directory build
	@scripts/phase tests $(MAKE) --no-print-directory test-release
	@scripts/phase asan $(MAKE) --no-print-directory test-asan

test-release:
	@ctest --test-dir build --output-on-failure -j $(JOBS)

# The quick loop while developing: everything not labelled slow.
test-quick: build
	@ctest --test-dir build --output-on-failure -j $(JOBS) -LE slow

test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build build-asan -j $(JOBS) --target aploop $(foreach m,$(ASAN_MODULES),aploop_$(m)_tests)
	@$(SANITIZER_ENV) ctest --test-dir build-asan --output-on-failure -j $(JOBS) \
	  -L '^($(ASAN_LABELS))$$' -LE '$(ASAN_EXCLUDE)'

check-format:
	@scripts/check-format

demo: build
	@scripts/demo

bench: build
	@scripts/run-benchmarks

fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzzers
	@for f in build-fuzz/bin/*_fuzz; do echo "== $$f"; "$$f" -max_total_time=$${FUZZ_SECONDS:-60} -print_final_stats=1 || exit 1; done

# Raspberry Pi (arm64): the modules a Pi robot runs, cross-compiled against an
# arm64 sysroot folder (build-arm64/sysroot) and tested under qemu-user.
# Not part of `make test` or CI (docs/development.md, "Raspberry Pi (arm64)").
ARM64_MODULES ?= core epf camera sim eval vo robot
ARM64_JOBS ?= 2
# The renderer of vo's test flights (the fixture of its slow tests) and the
# CLI with the commands of those modules (`aploop robot run` on the Pi).
ARM64_EXTRA_TARGETS ?= aploop_vo_testdata aploop
cross-arm64:
	@scripts/install-deps-arm64
	@cmake --preset arm64 >/dev/null
	@nice -n 15 cmake --build build-arm64/build -j $(ARM64_JOBS) \
	  --target $(foreach m,$(ARM64_MODULES),aploop_$(m)_tests) $(ARM64_EXTRA_TARGETS)

test-arm64: cross-arm64
	@scripts/test-arm64 build-arm64/build $(ARM64_JOBS) $(ARM64_MODULES)

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

tidy: build
	@git ls-files 'src/*.cpp' 'apps/*.cpp' | grep -v _test.cpp | xargs clang-tidy -p build --quiet

# make install PREFIX=/opt/aploop (default /usr/local): CLI, libraries,
# headers, CMake package and data (docs/development.md, "Installing").
PREFIX ?= /usr/local
install: build
	@cmake --install build --prefix $(PREFIX)

clean:
	@rm -rf build build-debug build-asan build-fuzz
