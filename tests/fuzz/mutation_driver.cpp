// A deterministic mutation fuzzer for the libFuzzer entry points of tests/fuzz,
// for compilers without libFuzzer (g++) and for the bounded runs of the suite.
//
//   fuzz_NAME [-seconds=S] [-runs=N] [-seed=K] [-timeout=T] [-max_len=B]
//             [-rss_limit_mb=M] [-artifact_prefix=P] CORPUS_DIR... | FILE...
//
// With folders: runs every seed file once, then mutates corpus entries (chosen
// by a seeded PRNG) until S seconds (OSPREY_FUZZ_SECONDS overrides -seconds)
// or N inputs; the same binary, corpus and seed give the same inputs in the
// same order. Mutations: bit flips, byte set/insert/delete, chunk delete,
// duplicate and copy, truncation, line delete/duplicate/swap, splicing with
// another entry, interesting numbers as text (0, -1, 2^31, 2^63, 1e308, nan,
// ...) and as 4- and 8-byte binary values in either byte order, long runs of
// one character, and separator tokens. Where the readers are compiled with
// -fsanitize-coverage=trace-pc, an input that reaches new code joins the
// corpus (coverage-guided); otherwise the corpus stays the seeds.
// With files: runs each once (reproducing an artifact).
//
// A finding stops the run with a non-zero exit and writes the input to
// P<kind>-<hash>: a sanitizer report (crash-), an exception the target let
// through (exception-: readers may throw only InputError or IoError), an
// input over the time limit T (timeout-) or over M MiB of memory (oom-).
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <unistd.h>

#include <cxxabi.h>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <typeinfo>
#include <vector>

#if defined(OSPREY_FUZZ_SANITIZED) && __has_include(<sanitizer/common_interface_defs.h>)
#include <sanitizer/common_interface_defs.h>
#define OSPREY_FUZZ_HAVE_SANITIZER_API 1
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

#ifdef OSPREY_FUZZ_SANITIZED
// Defaults the environment (ASAN_OPTIONS, UBSAN_OPTIONS) can override. A
// reader that sizes an allocation from a header must check it against the
// file: an allocation past 2 GiB is reported, not attempted. UBSan aborts so
// that the SIGABRT handler below saves the input (g++'s UBSan runtime does not
// call the death callback ASan's does).
extern "C" const char* __asan_default_options() {
  return "max_allocation_size_mb=2048:allocator_may_return_null=0:detect_leaks=1";
}
extern "C" const char* __ubsan_default_options() {
  return "print_stacktrace=1:abort_on_error=1";
}
#endif

// ---- coverage: the callback of -fsanitize-coverage=trace-pc (readers only)

namespace {
constexpr int kMapBits = 20;
uint8_t g_seen[size_t(1) << kMapBits];
size_t g_points = 0;  // distinct (hashed) basic blocks reached so far
}  // namespace

extern "C" char __executable_start;  // GNU linkers: the image base

extern "C" void __sanitizer_cov_trace_pc() {
  // Offsets from the image base, not addresses: the same under any ASLR
  // placement, so the corpus grows alike in every run.
  const uint64_t pc = reinterpret_cast<uintptr_t>(__builtin_return_address(0)) -
                      reinterpret_cast<uintptr_t>(&__executable_start);
  const size_t h = static_cast<size_t>((pc * 0x9E3779B97F4A7C15ull) >> (64 - kMapBits));
  if (!g_seen[h]) g_seen[h] = 1, ++g_points;
}

namespace {

using Bytes = std::vector<uint8_t>;

struct Options {
  double seconds = 30;
  long long runs = -1;  // no limit
  uint64_t seed = 1;
  int timeout = 10;
  size_t max_len = 65536;
  long rss_limit_mb = 2048;
  std::string artifact_prefix = "./";
};

// ---- the input being run, for the reports from signal handlers

const uint8_t* g_cur = nullptr;
size_t g_cur_size = 0;
const char* g_prefix = "./";
volatile sig_atomic_t g_written = 0;  // the current input's artifact is out

uint64_t fnv1a(const uint8_t* d, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t k = 0; k < n; ++k) h = (h ^ d[k]) * 1099511628211ull;
  return h;
}

void say(const char* s) {
  if (write(2, s, std::strlen(s)) < 0) return;
}

// Writes the current input to <prefix><kind>-<hash>; only async-signal-safe calls.
void write_artifact(const char* kind) {
  if (g_written || (!g_cur && g_cur_size)) return;
  g_written = 1;
  char path[4096];
  size_t n = 0;
  for (const char* s : {g_prefix, kind, "-"})
    for (; *s && n + 1 < sizeof path; ++s) path[n++] = *s;
  const uint64_t h = fnv1a(g_cur, g_cur_size);
  for (int k = 60; k >= 0 && n + 1 < sizeof path; k -= 4)
    path[n++] = "0123456789abcdef"[(h >> k) & 15];
  path[n] = '\0';
  const int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    size_t done = 0;
    while (done < g_cur_size) {
      const ssize_t w = write(fd, g_cur + done, g_cur_size - done);
      if (w <= 0) break;
      done += static_cast<size_t>(w);
    }
    close(fd);
  }
  say("==fuzz== the input is in ");
  say(path);
  say("\n");
}

void on_alarm(int) {
  say("\n==fuzz== TIMEOUT: one input ran past the per-input time limit (-timeout)\n");
  write_artifact("timeout");
#ifdef OSPREY_FUZZ_HAVE_SANITIZER_API
  __sanitizer_print_stack_trace();
#endif
  _exit(70);
}

#ifdef OSPREY_FUZZ_HAVE_SANITIZER_API
void on_sanitizer_death() {
  write_artifact("crash");
}
#endif

// abort() (FUZZ_CHECK, std::terminate) and, without sanitizers, the faults.
void on_fatal_signal(int sig) {
  write_artifact("crash");
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string demangle(const char* name) {
  int st = 0;
  char* d = abi::__cxa_demangle(name, nullptr, nullptr, &st);
  std::string r = st == 0 && d ? d : name;
  std::free(d);
  return r;
}

long max_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;  // Linux: KiB
}

// Runs one input under the time limit; exits on any finding.
void run_one(const Bytes& in, const Options& o) {
  // The target gets a buffer of exactly the input's size, so that a read
  // past its end is a heap overflow for the sanitizer.
  std::unique_ptr<uint8_t[]> copy(new uint8_t[in.size() ? in.size() : 1]);
  std::copy(in.begin(), in.end(), copy.get());
  g_cur = copy.get();
  g_cur_size = in.size();
  g_written = 0;
  itimerval t{};
  t.it_value.tv_sec = o.timeout;
  setitimer(ITIMER_REAL, &t, nullptr);
  try {
    LLVMFuzzerTestOneInput(copy.get(), in.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "\n==fuzz== EXCEPTION %s: %s\n(readers may throw only InputError or IoError)\n",
                 demangle(typeid(e).name()).c_str(), e.what());
    write_artifact("exception");
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "\n==fuzz== EXCEPTION of a type not derived from std::exception\n");
    write_artifact("exception");
    std::abort();
  }
  t.it_value.tv_sec = 0;
  setitimer(ITIMER_REAL, &t, nullptr);
  if (max_rss_mb() > o.rss_limit_mb) {
    std::fprintf(stderr, "\n==fuzz== OUT OF MEMORY: %ld MiB resident (-rss_limit_mb=%ld)\n",
                 max_rss_mb(), o.rss_limit_mb);
    write_artifact("oom");
    std::exit(71);
  }
  g_cur = nullptr;
  g_cur_size = 0;
}

// ---- mutations

struct Rng {
  uint64_t s;
  uint64_t next() {  // splitmix64
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  size_t below(size_t n) { return n ? static_cast<size_t>(next() % n) : 0; }
  bool chance(int one_in) { return below(static_cast<size_t>(one_in)) == 0; }
};

// Values at the edges of what readers convert: int and int64 limits, double
// overflow and underflow, the IEEE specials, and text that is almost a number.
const char* const kNumbers[] = {"0",
                                "-0",
                                "1",
                                "-1",
                                "2",
                                "3",
                                "255",
                                "256",
                                "65535",
                                "65536",
                                "2147483647",
                                "2147483648",
                                "-2147483648",
                                "-2147483649",
                                "4294967295",
                                "4294967296",
                                "9007199254740993",
                                "9223372036854775807",
                                "9223372036854775808",
                                "-9223372036854775809",
                                "18446744073709551616",
                                "1e308",
                                "-1e308",
                                "1e309",
                                "1e-308",
                                "4.9e-324",
                                "2.5e-324",
                                "nan",
                                "-nan",
                                "inf",
                                "-inf",
                                "NaN",
                                "Infinity",
                                "0x7fffffff",
                                "0x1p1024",
                                "1D400",
                                "1e",
                                "+",
                                "-",
                                ".",
                                "1.",
                                ".5",
                                "1e+",
                                "0.1234567890123456789",
                                "1_000",
                                "00",
                                "0b101",
                                "0o17",
                                "1e2147483648"};
const uint64_t kBinary[] = {0,
                            1,
                            2,
                            3,
                            4,
                            8,
                            12,
                            16,
                            0x7f,
                            0x80,
                            0xff,
                            0x7fff,
                            0x8000,
                            0xffff,
                            0x7fffffff,
                            0x80000000,
                            0xfffffffe,
                            0xffffffff,
                            0x100000000ull,
                            0x7fffffffffffffffull,
                            0x8000000000000000ull,
                            0xffffffffffffffffull,
                            0x7ff0000000000000ull,  // +inf
                            0x7ff8000000000000ull,  // nan
                            0x7fefffffffffffffull,  // largest double
                            0x0000000000000001ull,  // smallest subnormal
                            0x3ff0000000000000ull,  // 1.0
                            0x7f800000,
                            0x7fc00000,
                            0x3f800000};  // float inf, nan, 1
const char* const kTokens[] = {
    "\n", "\r\n", ",", ", ", " ", "\t",     "=",    "[",        "]",           "[[",
    "]]", "{",    "}", "\"", "'", "\"\"\"", "'''",  "#",        "\\",          ".",
    "-",  "+",    "e", "E",  "D", "\0",     "\xff", "\xc3\xa9", "\xef\xbb\xbf"};

bool is_num_char(uint8_t c) {
  return std::isdigit(c) || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E';
}

class Mutator {
 public:
  Mutator(uint64_t seed, size_t max_len) : rng_{seed}, max_len_(max_len) {}
  Rng& rng() { return rng_; }

  // One to four stacked mutations of `in` (`other`: a second entry for splicing).
  Bytes mutate(Bytes in, const Bytes& other) {
    const int n = 1 + static_cast<int>(rng_.below(4));
    for (int k = 0; k < n; ++k) one(in, other);
    if (in.size() > max_len_) in.resize(max_len_);
    return in;
  }

 private:
  size_t pos(const Bytes& b) { return rng_.below(b.size() + 1); }

  void insert(Bytes& b, size_t at, const std::string& s) {
    b.insert(b.begin() + static_cast<long>(std::min(at, b.size())), s.begin(), s.end());
  }

  // Replaces the number token around a random position (or inserts one).
  void number_text(Bytes& b) {
    const std::string v = kNumbers[rng_.below(std::size(kNumbers))];
    if (b.empty()) return insert(b, 0, v);
    size_t p = rng_.below(b.size());
    // Prefer a token that already is a number: scan ahead to the next digit.
    for (size_t k = 0; k < 64 && p < b.size() && !std::isdigit(b[p]); ++k) ++p;
    if (p >= b.size() || !std::isdigit(b[p])) return insert(b, pos(b), v);
    size_t lo = p, hi = p;
    while (lo > 0 && is_num_char(b[lo - 1])) --lo;
    while (hi < b.size() && is_num_char(b[hi])) ++hi;
    b.erase(b.begin() + static_cast<long>(lo), b.begin() + static_cast<long>(hi));
    insert(b, lo, v);
  }

  void binary_value(Bytes& b) {
    const uint64_t v = kBinary[rng_.below(std::size(kBinary))];
    const int width = rng_.chance(2) ? 4 : 8;
    if (b.size() < static_cast<size_t>(width)) return;
    const bool big = rng_.chance(2);
    // Aligned positions hit record markers and values of binary formats.
    size_t at = rng_.below(b.size() - width + 1);
    if (rng_.chance(2)) at -= at % 4;
    for (int k = 0; k < width; ++k) {
      const int shift = 8 * (big ? width - 1 - k : k);
      b[at + k] = static_cast<uint8_t>(v >> shift);
    }
  }

  // Start of the line holding `p`, and the offset past its newline.
  std::pair<size_t, size_t> line_at(const Bytes& b, size_t p) {
    size_t lo = p, hi = p;
    while (lo > 0 && b[lo - 1] != '\n') --lo;
    while (hi < b.size() && b[hi] != '\n') ++hi;
    return {lo, std::min(hi + 1, b.size())};
  }

  void one(Bytes& b, const Bytes& other) {
    switch (rng_.below(16)) {
      case 0:  // bit flip
        if (!b.empty()) b[rng_.below(b.size())] ^= static_cast<uint8_t>(1u << rng_.below(8));
        break;
      case 1:  // random byte
        if (!b.empty()) b[rng_.below(b.size())] = static_cast<uint8_t>(rng_.next());
        break;
      case 2:  // insert bytes
        for (size_t k = 0, n = 1 + rng_.below(4); k < n; ++k)
          b.insert(b.begin() + static_cast<long>(pos(b)), static_cast<uint8_t>(rng_.next()));
        break;
      case 3: {  // delete bytes
        if (b.empty()) break;
        const size_t at = rng_.below(b.size()),
                     n = 1 + rng_.below(std::min<size_t>(8, b.size() - at));
        b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        break;
      }
      case 4: {  // delete a chunk
        if (b.empty()) break;
        const size_t at = rng_.below(b.size()), n = 1 + rng_.below(b.size() - at);
        b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        break;
      }
      case 5: {  // duplicate a chunk in place, or copy it elsewhere
        if (b.empty()) break;
        const size_t at = rng_.below(b.size()),
                     n = 1 + rng_.below(std::min<size_t>(256, b.size() - at));
        const Bytes chunk(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        b.insert(b.begin() + static_cast<long>(rng_.chance(2) ? at : pos(b)), chunk.begin(),
                 chunk.end());
        break;
      }
      case 6:  // truncate
        b.resize(rng_.below(b.size() + 1));
        break;
      case 7: {  // splice: a prefix of this entry, a suffix of another
        if (other.empty()) break;
        const size_t cut = pos(b), from = rng_.below(other.size());
        b.resize(cut);
        b.insert(b.end(), other.begin() + static_cast<long>(from), other.end());
        break;
      }
      case 8:
      case 9:
        number_text(b);
        break;
      case 10:
        binary_value(b);
        break;
      case 11: {  // a long run of one character (long lines, long numbers, deep nesting)
        const char* fill = "9a, [\n\"#=-.0e";
        const char c = fill[rng_.below(std::strlen(fill))];
        const size_t n = size_t(1) << (4 + rng_.below(13));  // 16 .. 64 Ki
        insert(b, pos(b), std::string(n, c));
        break;
      }
      case 12: {  // a separator token
        const char* t = kTokens[rng_.below(std::size(kTokens))];
        insert(b, pos(b), *t ? std::string(t) : std::string(1, '\0'));
        break;
      }
      case 13: {  // delete a line
        if (b.empty()) break;
        const auto [lo, hi] = line_at(b, rng_.below(b.size()));
        b.erase(b.begin() + static_cast<long>(lo), b.begin() + static_cast<long>(hi));
        break;
      }
      case 14: {  // duplicate a line (repeated keys, rows, headers)
        if (b.empty()) break;
        const auto [lo, hi] = line_at(b, rng_.below(b.size()));
        const Bytes line(b.begin() + static_cast<long>(lo), b.begin() + static_cast<long>(hi));
        b.insert(b.begin() + static_cast<long>(
                                 rng_.chance(2) ? lo : line_at(b, rng_.below(b.size())).first),
                 line.begin(), line.end());
        break;
      }
      case 15: {  // swap two lines (order: shuffled rows, a header after data)
        if (b.empty()) break;
        auto a = line_at(b, rng_.below(b.size())), c = line_at(b, rng_.below(b.size()));
        if (a.first > c.first) std::swap(a, c);
        if (a.second > c.first) break;  // the same line
        const Bytes la(b.begin() + static_cast<long>(a.first),
                       b.begin() + static_cast<long>(a.second));
        const Bytes lc(b.begin() + static_cast<long>(c.first),
                       b.begin() + static_cast<long>(c.second));
        Bytes r(b.begin(), b.begin() + static_cast<long>(a.first));
        r.insert(r.end(), lc.begin(), lc.end());
        r.insert(r.end(), b.begin() + static_cast<long>(a.second),
                 b.begin() + static_cast<long>(c.first));
        r.insert(r.end(), la.begin(), la.end());
        r.insert(r.end(), b.begin() + static_cast<long>(c.second), b.end());
        b.swap(r);
        break;
      }
    }
  }

  Rng rng_;
  size_t max_len_;
};

// ---- command line and corpus

Bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool flag(const std::string& a, const char* name, std::string& value) {
  const std::string pre = std::string("-") + name + "=";
  if (a.rfind(pre, 0) != 0) return false;
  value = a.substr(pre.size());
  return true;
}

[[noreturn]] void usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [-seconds=S] [-runs=N] [-seed=K] [-timeout=T] [-max_len=B] "
               "[-rss_limit_mb=M] [-artifact_prefix=P] CORPUS_DIR... | FILE...\n",
               argv0);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  Options o;
  std::vector<std::filesystem::path> dirs, files;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    std::string v;
    try {
      if (flag(a, "seconds", v))
        o.seconds = std::stod(v);
      else if (flag(a, "runs", v))
        o.runs = std::stoll(v);
      else if (flag(a, "seed", v))
        o.seed = std::stoull(v);
      else if (flag(a, "timeout", v))
        o.timeout = std::stoi(v);
      else if (flag(a, "max_len", v))
        o.max_len = std::stoul(v);
      else if (flag(a, "rss_limit_mb", v))
        o.rss_limit_mb = std::stol(v);
      else if (flag(a, "artifact_prefix", v))
        o.artifact_prefix = v;
      else if (!a.empty() && a[0] == '-')
        usage(argv[0]);
      else if (std::filesystem::is_directory(a))
        dirs.push_back(a);
      else if (std::filesystem::is_regular_file(a))
        files.push_back(a);
      else
        usage(argv[0]);
    } catch (const std::logic_error&) {
      usage(argv[0]);
    }
  }
  if (const char* s = std::getenv("OSPREY_FUZZ_SECONDS")) o.seconds = std::atof(s);
  if (dirs.empty() && files.empty()) usage(argv[0]);
  g_prefix = o.artifact_prefix.c_str();
  std::signal(SIGALRM, on_alarm);
  std::signal(SIGABRT, on_fatal_signal);
#ifdef OSPREY_FUZZ_HAVE_SANITIZER_API
  __sanitizer_set_death_callback(on_sanitizer_death);  // the sanitizers handle the faults
#else
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, on_fatal_signal);
#endif

  if (!files.empty()) {  // reproduce
    for (auto& f : files) {
      std::fprintf(stderr, "running %s\n", f.c_str());
      run_one(read_file(f), o);
    }
    std::fprintf(stderr, "%zu input(s): no failure\n", files.size());
    return 0;
  }

  // Seeds in a fixed order (directory listings are not sorted).
  std::vector<std::filesystem::path> seeds;
  for (auto& d : dirs)
    for (auto& e : std::filesystem::recursive_directory_iterator(d))
      if (e.is_regular_file()) seeds.push_back(e.path());
  std::sort(seeds.begin(), seeds.end());
  std::vector<Bytes> corpus;
  for (auto& s : seeds) corpus.push_back(read_file(s));
  if (corpus.empty()) corpus.emplace_back();

  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  long long execs = 0;
  for (auto& c : corpus) run_one(c, o), ++execs;
  const size_t seed_points = g_points;
  std::fprintf(stderr, "%s: %zu seed input(s), coverage %zu points; seed %llu, %g s budget\n",
               argv[0], corpus.size(), seed_points, static_cast<unsigned long long>(o.seed),
               o.seconds);

  Mutator m(o.seed, o.max_len);
  const size_t max_corpus = 4096;
  long long next_report = 1024;
  while ((o.runs < 0 || execs < o.runs) && elapsed() < o.seconds) {
    const Bytes& base = corpus[m.rng().below(corpus.size())];
    const Bytes& other = corpus[m.rng().below(corpus.size())];
    Bytes in = m.mutate(base, other);
    const size_t before = g_points;
    run_one(in, o);
    ++execs;
    if (g_points > before && corpus.size() < max_corpus) corpus.push_back(std::move(in));
    if (execs >= next_report) {
      std::fprintf(stderr, "#%lld  coverage %zu  corpus %zu  %.0f exec/s\n", execs, g_points,
                   corpus.size(), execs / std::max(elapsed(), 1e-9));
      next_report *= 4;
    }
  }
  const double t = elapsed();
  std::fprintf(stderr,
               "%s: done, %lld inputs in %.1f s (%.0f exec/s), coverage %zu points (seeds %zu), "
               "corpus %zu (seeds %zu), no crash, exception, timeout or oom\n",
               argv[0], execs, t, execs / std::max(t, 1e-9), g_points, seed_points, corpus.size(),
               seeds.size());
  return 0;
}
