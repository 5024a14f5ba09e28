// Fuzz target: the unsteady checkpoint.bin (io/record_file.hpp, what
// UnsteadyRun::read_checkpoint parses before it touches the solver) and the
// text records it holds (structure/state_io.hpp: meta, solver, the response).
// Two passes per input: the bytes as they are (the checksum must refuse
// almost every mutation: the whole of a format-3 file is covered), and the
// bytes with the checksum record made valid again (pack_records of the parsed
// records), so that the record parser and the state readers behind the
// checksum are fuzzed too. On an accepted file the records must pack back to
// a file that parses to the same records.
#include "fuzz_target.hpp"
#include "io/record_file.hpp"
#include "structure/response.hpp"
#include "structure/state_io.hpp"

using namespace osprey;

namespace {

const std::string kMagic = "OSPREY-UNSTEADY-CHECKPOINT-";

// What read_checkpoint reads from the text records, in its order.
void read_state(io::RecordFile& f) {
  if (f.records.count("meta")) {
    structure::StateReader meta(f.records["meta"], "f");
    meta.integer("step");
    meta.integer("total_cycles");
    meta.integer("unconverged");
    meta.real("dtau");
    meta.real("circulation");
    for (int k = 0; k < 3; ++k)
      meta.real(k == 0 ? "loads.cl" : k == 1 ? "loads.cm_ea" : "loads.cd");
    for (int k = 0; k < 6; ++k) meta.real("grid");
  }
  if (f.records.count("solver")) {
    structure::StateReader sv(f.records["solver"], "f");
    sv.word("model");
    sv.integer("iterations");
  }
  if (f.records.count("response")) {
    structure::StateReader r(f.records["response"], "f");
    const structure::ResponseSeries s = structure::read_response_state(r);
    FUZZ_CHECK(s.h_over_b.size() == s.size() && s.alpha_deg.size() == s.size(),
               "response columns of other lengths");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = fuzz::text(data, size);
  fuzz::expect_reader_errors([&] {
    io::RecordFile f = io::parse_records(bytes, "f", kMagic, 3);
    FUZZ_CHECK(f.format < 3 || f.verified, "a format-3 file accepted without its checksum");
    read_state(f);
  });
  // Behind the checksum: the parsed records (from a lenient format-2 reading
  // of the same bytes) sealed again.
  std::string sealed = bytes;
  const size_t eol = sealed.find('\n');
  if (sealed.compare(0, kMagic.size(), kMagic) != 0 || eol == std::string::npos) return 0;
  sealed.replace(kMagic.size(), eol - kMagic.size(), "2");
  fuzz::expect_reader_errors([&] {
    io::RecordFile f = io::parse_records(sealed, "f", kMagic, 3);
    f.records.erase("crc32");  // the checksum record's name is reserved in format 3
    std::vector<std::pair<std::string, std::string>> recs(f.records.begin(), f.records.end());
    const std::string again = io::pack_records(kMagic, 3, recs);
    io::RecordFile g = fuzz::must_accept(
        "the records pack back", [&] { return io::parse_records(again, "again", kMagic, 3); });
    FUZZ_CHECK(g.verified && g.records == f.records, "packed records read back differently");
    read_state(g);
  });
  return 0;
}
