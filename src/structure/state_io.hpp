// Exact text serialisation of solver state for checkpoints: every double is
// written as a C99 hexadecimal float ("%a"), which strtod reads back to the
// same bits, so a restored run continues bit-identically. Records are
// "key value" lines read back in the order written; a mismatch names the key.
#pragma once
#include <string>
#include <vector>

namespace osprey::structure {

class StateWriter {
 public:
  void put(const std::string& key, double v);
  void put(const std::string& key, long long v);
  void put(const std::string& key, const std::string& word);  // one word, no spaces
  const std::string& str() const { return text_; }

 private:
  std::string text_;
};

class StateReader {
 public:
  // `what` names the checkpoint in error messages.
  StateReader(const std::string& text, std::string what);
  double real(const std::string& key);
  long long integer(const std::string& key);
  std::string word(const std::string& key);
  // Key-value pairs left to read (a count read from the file is checked
  // against it before anything is sized by it).
  size_t remaining() const { return (tokens_.size() - pos_) / 2; }
  const std::string& what() const { return what_; }

 private:
  std::string next(const std::string& key);
  std::vector<std::string> tokens_;
  size_t pos_ = 0;
  std::string what_;
};

}  // namespace osprey::structure
