#pragma once
// OutputFile: a report file written under a temporary name beside its destination and
// renamed into place by commit(), so that a full disk, a failed write or a stop never
// leaves a file that looks complete. Every failure throws std::runtime_error naming the
// file (`ctrlsweep report` exits 1). Movable, not copyable; the destructor removes an
// uncommitted temporary.

#include <filesystem>
#include <fstream>
#include <string_view>

namespace ctrlsweep::reports {

class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path destination);
  ~OutputFile();
  OutputFile(OutputFile&&) = default;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  std::ostream& stream() { return stream_; }
  // Flushes, checks every write, closes and renames the file into place.
  void commit();

 private:
  std::filesystem::path destination_, temporary_;
  std::ofstream stream_;
  bool committed_ = false;
};

// The whole file at once, through an OutputFile.
void write_file(const std::filesystem::path& destination, std::string_view content);

}  // namespace ctrlsweep::reports
