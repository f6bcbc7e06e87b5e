/* The table of functions the MPI plug-in (mpi_plugin.c) exports, shared with the
 * loader (mpi_launch.cpp). A plain C interface: the plug-in and the program share no
 * C++ runtime. Bump the version with any change to the table. */
#ifndef CTRLSWEEP_MPI_PLUGIN_H
#define CTRLSWEEP_MPI_PLUGIN_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CTRLSWEEP_MPI_API_VERSION 1

struct ctrlsweep_mpi_api {
  int version;
  /* MPI_Init_thread (funneled) and a private duplicate of MPI_COMM_WORLD; 0 or -1 with error. */
  int (*start)(char* error, size_t error_size);
  int (*rank)(void);
  int (*size)(void);
  /* Non-blocking send of a copy of the bytes; 0 or -1 with error. */
  int (*send)(int destination, int tag, const void* data, size_t bytes, char* error, size_t error_size);
  /* Frees delivered sends; returns how many are still in flight. */
  int (*progress)(void);
  /* 1 with the waiting message's source, tag and size, 0 when none has arrived. */
  int (*probe)(int* source, int* tag, size_t* bytes);
  /* Receives the message probe() reported; 0 or -1 with error. */
  int (*receive)(int source, int tag, void* buffer, size_t bytes, char* error, size_t error_size);
  /* Waits up to timeout_seconds for every send and for every rank to call it (a
   * barrier), then frees the communicator and calls MPI_Finalize: 0; or -1, MPI left as
   * it is, when a send or a rank is still missing. */
  int (*finish)(double timeout_seconds);
};

/* The plug-in's one exported symbol. */
const struct ctrlsweep_mpi_api* ctrlsweep_mpi_get_api(void);
typedef const struct ctrlsweep_mpi_api* (*ctrlsweep_mpi_get_api_function)(void);

#ifdef __cplusplus
}
#endif

#endif
