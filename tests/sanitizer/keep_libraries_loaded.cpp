// Preloaded into the instrumented test runs (tests/CMakeLists.txt): Vulkan drivers keep
// allocations in their own globals, and once the loader unloads them at vkDestroyInstance
// LeakSanitizer can no longer see those references and reports the blocks as leaks from
// an unknown module. A dlclose that unloads nothing keeps them reachable; a block no
// longer referenced from anywhere is still a leak.
extern "C" int dlclose(void*) { return 0; }
