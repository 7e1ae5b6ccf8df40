#include "commands.hpp"

int main(int argc, char** argv) { return pem::cli::pemrender_command(pem::cli::Args(argv + 1, argv + argc)); }
