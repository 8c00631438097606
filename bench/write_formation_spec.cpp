// Writes the ring formation of N robots (bench/formation_spec.hpp) to a spec file, so the build
// can generate its code for bench/formation_bench.cpp.  usage: write_formation_spec N FILE
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "formation_spec.hpp"

int main(int argc, char** argv) {
  if (argc != 3 || std::atoi(argv[1]) < 1) {
    std::cerr << "usage: write_formation_spec N FILE\n";
    return 2;
  }
  std::ofstream out(argv[2]);
  out << pcdgen::bench::formation_spec(std::atoi(argv[1]), /*controllers=*/true);
  return out.good() ? 0 : 1;
}
