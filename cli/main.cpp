// placeholder, replaced by the command-line front end
#include "core/version.hpp"
#include <cstdio>
int main() { std::printf("deform %s\n", deform::version()); return 0; }
