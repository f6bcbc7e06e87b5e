#pragma once
// Whether this process was started by an MPI launcher, and MPI for it when it was.
//
// A plain `ctrlsweep run` must start exactly as without MPI: no MPI library is linked
// into the program. The launcher is recognised from the environment it gives its
// processes (Open MPI's mpirun: OMPI_COMM_WORLD_SIZE; MPICH/Hydra and Slurm's srun with
// PMI-2: PMI_SIZE; srun with PMIx: PMIX_RANK and SLURM_STEP_NUM_TASKS); only then is the
// MPI plug-in (libctrlsweep_mpi.so, built when CMake
// finds MPI) loaded and MPI initialised.

#include <memory>
#include <optional>

#include "sweeps/distributed/communicator.hpp"

namespace ctrlsweep::distributed {

// The number of ranks the launcher started, if it started this process; nullopt for a
// process started any other way.
std::optional<int> launched_world_size();

// Loads the plug-in and initialises MPI. Throws InputError when this build has no MPI
// plug-in (the message says how to run instead) and std::runtime_error when MPI fails
// to start.
std::unique_ptr<Communicator> start_mpi();

}  // namespace ctrlsweep::distributed
