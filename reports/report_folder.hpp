#pragma once
// The folder a report is written into. `report --out DIR` writes into a folder that is
// new, empty, or holds an earlier ctrlsweep report; a folder with anything else in it is
// refused before anything is written (a report must not mix with, or delete, someone's
// files). A report lists every file it wrote in DIR/.ctrlsweep-report; writing a new
// report into the folder replaces the old one: the new files are written, then the old
// report's files that the new one did not write are removed, and nothing else is. A
// report written before the list existed is recognised by its index.html, and its own
// kinds of files (figures/*.svg|.dat|.gp|.log, csv/*.csv, index.html, report.md) are what it
// wrote. The list is read as untrusted: an entry outside those places is ignored.

#include <filesystem>
#include <string>
#include <vector>

namespace ctrlsweep::reports {

inline constexpr const char* kReportManifest = ".ctrlsweep-report";

// The files of the report already in `directory` (relative paths; empty for a new or
// empty folder). Throws InputError for a folder that holds something else, or a path
// that is not a folder.
std::vector<std::string> previous_report_files(const std::filesystem::path& directory);

// Writes the manifest of `files` (relative paths), then removes the files of
// `previous` that are not among them.
void finish_report_folder(const std::filesystem::path& directory, const std::vector<std::string>& files,
                          const std::vector<std::string>& previous);

}  // namespace ctrlsweep::reports
