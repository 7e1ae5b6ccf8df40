# The README's two set-up commands: `make run` and `make test`. The service runs from the
# optimised build; the tests build their own, under ASan and UBSan with the fuzz targets.
BUILD_DIR      ?= build
PRESET         ?= release
TEST_BUILD_DIR ?= build-check
TEST_PRESET    ?= check
JOBS           ?= $(shell nproc)

.PHONY: deps configure build run test clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) -B $(BUILD_DIR) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/cli/pemrender serve

test: deps
	@scripts/install-test-tools.sh
	@cmake --preset $(TEST_PRESET) -B $(TEST_BUILD_DIR) >/dev/null
	@cmake --build $(TEST_BUILD_DIR) -j $(JOBS)
	PEM_VALIDATION=1 ctest --test-dir $(TEST_BUILD_DIR) --output-on-failure -j $(JOBS)

clean:
	rm -rf build build-check out
