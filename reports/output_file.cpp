#include "reports/output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

namespace ctrlsweep::reports {

OutputFile::OutputFile(std::filesystem::path destination)
    : destination_(std::move(destination)),
      temporary_(destination_.string() + fmt::format(".partial-{}", static_cast<long>(::getpid()))) {
  stream_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!stream_) {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", destination_.string(), std::strerror(errno)));
  }
}

OutputFile::~OutputFile() {
  if (committed_) return;
  stream_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void OutputFile::commit() {
  stream_.flush();
  const bool written = static_cast<bool>(stream_);
  stream_.close();
  if (!written || stream_.fail()) {
    throw std::runtime_error(
        fmt::format("writing '{}' failed (disk full or file system error)", destination_.string()));
  }
  std::error_code ec;
  std::filesystem::rename(temporary_, destination_, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot move '{}' into place: {}", destination_.string(), ec.message()));
  committed_ = true;
}

void write_file(const std::filesystem::path& destination, std::string_view content) {
  OutputFile file(destination);
  file.stream().write(content.data(), static_cast<std::streamsize>(content.size()));
  file.commit();
}

}  // namespace ctrlsweep::reports
