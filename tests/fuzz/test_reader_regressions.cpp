// Defects the fuzz targets found in the readers, one test each (the inputs
// that found them are in corpus/, so the fuzz runs replay them too).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "mesh/plot3d.hpp"
#include "structure/response.hpp"

namespace fs = std::filesystem;
using namespace osprey;

namespace {

fs::path write(const std::string& name, const std::string& bytes) {
  const fs::path p =
      fs::temp_directory_path() / ("osprey_reader_regressions_" + std::to_string(::getpid()));
  fs::create_directories(p);
  std::ofstream(p / name, std::ios::binary) << bytes;
  return p / name;
}

std::string error_of(const fs::path& p) {
  try {
    mesh::read_plot3d(p.string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void put_u32(std::string& s, uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>(v >> (8 * k));
}

}  // namespace

// Fortran 'D' exponents between commas: the token ended at white space only,
// so "0.5D0,1.0D0" read as one number and the file fitted no layout.
TEST(Plot3dReader, CommaSeparatedFortranExponentsReadEveryNumber) {
  const fs::path p = write("d_commas.p2dfmt",
                           "3 2\n0.0D0,0.5D0,1.0D0,0.0D0,0.5D0,1.0D0\n"
                           "0.0d0, 0.0d0, 0.0d0, 1.0d0, 1.0d0, 1.0d0\n");
  const mesh::Grid g = mesh::read_plot3d(p.string());
  ASSERT_EQ(g.blocks.size(), 1u);
  EXPECT_EQ(g.blocks[0].x[1], 0.5);
  EXPECT_EQ(g.blocks[0].y[4], 1.0);
  // A token that is not a whole number was read as its prefix ("1.5D" as 1.5).
  for (const char* bad : {"1.5D", "1.5Dx", "2.0D+"}) {
    const std::string m = error_of(
        write("bad_d.p2dfmt", std::string("3 2\n0 0.5 1 0 0.5 ") + bad + "\n0 0 0 1 1 1\n"));
    EXPECT_NE(m.find("is not a number"), std::string::npos) << bad << ": " << m;
  }
}

// A dimension of 400 digits reads as inf, and converting it to an integer was
// undefined; a dimension past the count of numbers cannot fit anyway.
TEST(Plot3dReader, HugeFormattedDimensionsAreRefused) {
  const std::string m = error_of(write("inf_dims.p2dfmt", std::string(400, '9') + " 2\n0 0 0 0\n"));
  EXPECT_NE(m.find("fit no 2-D layout"), std::string::npos) << m;
  const std::string n = error_of(write("big_dims.p2dfmt", "100000 100000\n0 0 0 0\n"));
  EXPECT_NE(n.find("fit no 2-D layout"), std::string::npos) << n;
}

// Unformatted dimensions are allocated before the coordinate record was
// checked: 2^31 - 1 squared nodes was std::bad_alloc (or the OOM killer),
// not an input error.
TEST(Plot3dReader, UnformattedDimensionsMustFitTheRecord) {
  std::string s;
  put_u32(s, 8);
  put_u32(s, 2147483647u);
  put_u32(s, 2147483647u);
  put_u32(s, 8);
  put_u32(s, 16);
  s += std::string(16, '\0');
  put_u32(s, 16);
  const std::string m = error_of(write("huge.x", s));
  EXPECT_NE(m.find("cannot hold them"), std::string::npos) << m;
}

// response.csv (osprey analyze and run write it) had tau at 12 digits: times
// closer than that merged and the file did not read back.
TEST(ResponseCsv, TheWrittenFileReadsBackWithCloseTimes) {
  const std::string text =
      "tau,h_over_b,alpha_deg\n1.0000000000001,0,1\n1.0000000000002,0.1,-1\n"
      "1.0000000000003,0,1\n";
  const structure::ResponseSeries r = structure::parse_response_csv(text, "in.csv");
  const structure::ResponseSeries back =
      structure::parse_response_csv(structure::response_csv_text(r), "written.csv");
  EXPECT_EQ(back.tau, r.tau);
}
