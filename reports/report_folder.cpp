#include "reports/report_folder.hpp"

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "reports/output_file.hpp"

namespace ctrlsweep::reports {
namespace {

namespace fs = std::filesystem;

// How every index.html a report writes begins.
constexpr std::string_view kIndexStart = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">";
constexpr std::string_view kIndexTitle = "<title>ctrlsweep report</title>";

// A relative path a report can have written: index.html, report.md, or one plain file
// name under figures/ or csv/ with the extension the report gives such files.
bool is_report_file(const std::string& entry) {
  if (entry == "index.html" || entry == "report.md") return true;
  const fs::path p(entry);
  const auto parts = std::distance(p.begin(), p.end());
  if (parts != 2 || p.is_absolute()) return false;
  const std::string folder = p.begin()->string(), name = p.filename().string(), ext = p.extension().string();
  if (name.empty() || name[0] == '.' || name.find_first_of("/\\") != std::string::npos) return false;
  if (folder == "figures") return ext == ".svg" || ext == ".dat" || ext == ".gp" || ext == ".log";
  return folder == "csv" && ext == ".csv";
}

std::string head_of(const fs::path& path, std::size_t bytes) {
  std::ifstream f(path, std::ios::binary);
  std::string text(bytes, '\0');
  f.read(text.data(), static_cast<std::streamsize>(bytes));
  text.resize(static_cast<std::size_t>(f.gcount()));
  return text;
}

}  // namespace

std::vector<std::string> previous_report_files(const fs::path& directory) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(directory, ec);
  if (!fs::exists(status)) return {};
  if (!fs::is_directory(status)) {
    throw InputError(fmt::format("--out {}: not a folder", directory.string()));
  }
  if (fs::is_empty(directory, ec)) return {};
  std::vector<std::string> files;
  if (fs::is_regular_file(directory / kReportManifest, ec)) {
    std::istringstream list(head_of(directory / kReportManifest, 16u << 20));
    for (std::string line; std::getline(list, line);) {
      if (is_report_file(line)) files.push_back(line);
    }
    return files;
  }
  const std::string index = head_of(directory / "index.html", 256);
  if (index.rfind(kIndexStart, 0) == 0 && index.find(kIndexTitle) != std::string::npos) {
    // A report from before the manifest: its own kinds of files.
    files = {"index.html", "report.md"};
    for (const char* folder : {"figures", "csv"}) {
      if (!fs::is_directory(fs::symlink_status(directory / folder, ec))) continue;
      for (const fs::directory_entry& e : fs::directory_iterator(directory / folder, ec)) {
        const std::string entry = std::string(folder) + "/" + e.path().filename().string();
        if (e.is_regular_file(ec) && !e.is_symlink(ec) && is_report_file(entry)) files.push_back(entry);
      }
    }
    return files;
  }
  throw InputError(fmt::format("--out {}: the folder is not empty and holds no ctrlsweep report; give a new or empty "
                               "folder, or one an earlier report was written into (nothing was written)",
                               directory.string()));
}

void finish_report_folder(const fs::path& directory, const std::vector<std::string>& files,
                          const std::vector<std::string>& previous) {
  {
    OutputFile manifest(directory / kReportManifest);
    for (const std::string& f : files) manifest.stream() << f << "\n";
    manifest.commit();
  }
  const std::set<std::string> current(files.begin(), files.end());
  std::error_code ec;
  for (const std::string& old : previous) {
    if (current.count(old) || !is_report_file(old)) continue;
    const fs::path parent = (directory / old).parent_path();
    // Never through a link: a figures/ or csv/ that points elsewhere is not the report's.
    if (parent != directory && fs::is_symlink(fs::symlink_status(parent, ec))) continue;
    const fs::file_status s = fs::symlink_status(directory / old, ec);
    if (fs::is_regular_file(s) || fs::is_symlink(s)) fs::remove(directory / old, ec);
  }
}

}  // namespace ctrlsweep::reports
