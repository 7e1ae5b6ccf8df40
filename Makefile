# The README's two set-up commands: `make run` and `make test`.
BUILD_DIR ?= build
PRESET    ?= release
JOBS      ?= $(shell nproc)

.PHONY: deps configure build run test sanitize clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) -B $(BUILD_DIR) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	$(BUILD_DIR)/cli/pemrender serve

test: build
	@scripts/install-test-tools.sh
	PEM_VALIDATION=1 ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

sanitize:
	@$(MAKE) test PRESET=sanitize BUILD_DIR=build-sanitize

clean:
	rm -rf build build-sanitize out
