# The two commands of the README: `make demo` and `make test`. Both install
# missing Debian packages first (scripts/install-deps skips what is present).
JOBS ?= $(shell nproc)

.PHONY: all deps build test demo bench fuzz format tidy clean

all: build

deps:
	@scripts/install-deps

build: deps
	@cmake --preset release >/dev/null
	@cmake --build build -j $(JOBS)

test: build
	@ctest --test-dir build --output-on-failure -j $(JOBS)

demo: build
	@scripts/demo

bench: build
	@scripts/run-benchmarks

fuzz: deps
	@cmake --preset fuzz >/dev/null
	@cmake --build build-fuzz -j $(JOBS) --target fuzzers
	@for f in build-fuzz/bin/*_fuzz; do echo "== $$f"; "$$f" -max_total_time=$${FUZZ_SECONDS:-60} -print_final_stats=1 || exit 1; done

format:
	@git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

tidy: build
	@git ls-files 'src/*.cpp' 'apps/*.cpp' | grep -v _test.cpp | xargs clang-tidy -p build --quiet

clean:
	@rm -rf build build-debug build-asan build-fuzz
