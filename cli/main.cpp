#include <cstdio>
int main() { std::puts("pemrender"); return 0; }
