#include "sweeps/distributed/mpi_launch.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "engine/common/input_error.hpp"
#include "sweeps/distributed/mpi_plugin.h"

namespace ctrlsweep::distributed {
namespace {

std::optional<int> environment_count(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 1 || value > 1'000'000) return std::nullopt;
  return static_cast<int>(value);
}

class MpiCommunicator final : public Communicator {
 public:
  explicit MpiCommunicator(const struct ctrlsweep_mpi_api* api) : api_(api) {
    char error[512] = "";
    if (api_->start(error, sizeof error) != 0) throw std::runtime_error(fmt::format("MPI did not start: {}", error));
    rank_ = api_->rank();
    size_ = api_->size();
  }
  ~MpiCommunicator() override = default;  // see finalize(): exiting without it ends the job

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void send(int destination, MessageTag tag, std::vector<std::byte> bytes) override {
    char error[512] = "";
    if (api_->send(destination, static_cast<int>(tag), bytes.data(), bytes.size(), error, sizeof error) != 0) {
      throw std::runtime_error(fmt::format("MPI send to rank {} failed: {}", destination, error));
    }
  }

  std::optional<Message> poll() override {
    int source = -1, tag = 0;
    std::size_t bytes = 0;
    if (api_->probe(&source, &tag, &bytes) == 0) return std::nullopt;
    Message message;
    message.source = source;
    message.tag = static_cast<MessageTag>(tag);
    message.bytes.resize(bytes);
    char error[512] = "";
    if (api_->receive(source, tag, message.bytes.data(), bytes, error, sizeof error) != 0) {
      throw std::runtime_error(fmt::format("MPI receive from rank {} failed: {}", source, error));
    }
    return message;
  }

  bool finalize() override { return api_->finish(120.0) == 0; }

 private:
  const struct ctrlsweep_mpi_api* api_;
  int rank_ = 0, size_ = 1;
};

}  // namespace

std::optional<int> launched_world_size() {
  if (auto size = environment_count("OMPI_COMM_WORLD_SIZE")) return size;  // Open MPI's mpirun
  if (auto size = environment_count("PMI_SIZE")) return size;              // MPICH/Hydra, srun --mpi=pmi2
  // srun --mpi=pmix: PMIx names the rank, Slurm the size of the step.
  if (std::getenv("PMIX_RANK") != nullptr) return environment_count("SLURM_STEP_NUM_TASKS");
  return std::nullopt;
}

std::unique_ptr<Communicator> start_mpi() {
  // The plug-in sits beside the program in the build tree and in the installed library
  // directory (CTRLSWEEP_MPI_PLUGIN_DIR, relative to the program's directory).
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path directory = ec ? std::filesystem::path() : program.parent_path();
  const std::filesystem::path candidates[] = {directory / "libctrlsweep_mpi.so",
                                              directory / CTRLSWEEP_MPI_PLUGIN_DIR / "libctrlsweep_mpi.so"};
  std::string tried;
  for (const std::filesystem::path& path : candidates) {
    if (!std::filesystem::exists(path, ec)) {
      tried += fmt::format("{}{}", tried.empty() ? "" : ", ", path.lexically_normal().string());
      continue;
    }
    // RTLD_GLOBAL: Open MPI loads its own components later, and they resolve symbols of
    // libmpi, which must therefore be global.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (handle == nullptr) throw std::runtime_error(fmt::format("cannot load the MPI plug-in {}: {}", path.string(), dlerror()));
    auto api_function = reinterpret_cast<ctrlsweep_mpi_get_api_function>(dlsym(handle, "ctrlsweep_mpi_get_api"));
    const struct ctrlsweep_mpi_api* api = api_function != nullptr ? api_function() : nullptr;
    if (api == nullptr || api->version != CTRLSWEEP_MPI_API_VERSION) {
      throw std::runtime_error(fmt::format("{} is not the MPI plug-in of this ctrlsweep build", path.string()));
    }
    // The handle is never closed: MPI stays loaded until the process exits.
    return std::make_unique<MpiCommunicator>(api);
  }
  throw InputError(fmt::format(
      "started by an MPI launcher, but this ctrlsweep was built without MPI (no MPI plug-in: {}); install the MPI "
      "development package and rebuild, or run without mpirun (--shard i/N on each machine, then `ctrlsweep merge`)",
      tried));
}

}  // namespace ctrlsweep::distributed
