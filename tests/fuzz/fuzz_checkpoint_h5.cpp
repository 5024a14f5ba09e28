// Fuzz target: the HDF5 field and checkpoint files (io/flow_file.hpp): the
// integrity check of their user block (size and CRC-32 of the whole file),
// which every read runs before HDF5 sees a byte. A mutated file must be
// refused there; one that passes (the unchanged seed, or a mutation of the
// zero padding that leaves the CRC valid by chance: 1 in 2^32) is read in
// full and written back to the same contents. HDF5's own parser is not the
// target: damaged files never reach it (a plain HDF5 file without the user
// block, as written before the checksums, is read as before and is outside
// this target, see tests/fuzz/README.md).
#include "fuzz_target.hpp"
#include "io/flow_file.hpp"

using namespace osprey;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = fuzz::text(data, size);
  fuzz::expect_reader_errors([&] {
    if (io::check_image(bytes, "f") != io::ImageCheck::Verified) return;
    const io::FileData d = io::read_image(bytes, "f");
    const io::FileData back = fuzz::must_accept("the image written again reads back", [&] {
      return io::read_image(io::file_image("again", d), "again");
    });
    FUZZ_CHECK(back.blocks.size() == d.blocks.size() && back.attributes == d.attributes &&
                   back.texts == d.texts,
               "the file written again reads back differently");
  });
  return 0;
}
