/* The MPI plug-in of ctrlsweep: a C table of the few MPI calls an MPI run makes
 * (communicator.hpp). Built as a loadable module against the system's MPI and loaded
 * with dlopen only when the process was started by an MPI launcher, so that a plain run
 * loads no MPI library at all. Written in C: it shares no C++ runtime with the program.
 *
 * Sends are non-blocking: each message is copied, handed to MPI_Isend and freed when
 * MPI_Test reports it delivered. Errors return MPI's error string instead of aborting
 * (MPI_ERRORS_RETURN on the duplicated communicator). */
#include <limits.h>
#include <stdio.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sweeps/distributed/mpi_plugin.h"

struct pending_send {
  MPI_Request request;
  void* buffer;
  struct pending_send* next;
};

static MPI_Comm g_comm = MPI_COMM_NULL;
static struct pending_send* g_sends = NULL;

static int fail(int code, char* error, size_t error_size) {
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  if (MPI_Error_string(code, text, &length) != MPI_SUCCESS) snprintf(text, sizeof text, "MPI error %d", code);
  if (error != NULL && error_size > 0) snprintf(error, error_size, "%s", text);
  return -1;
}

static int start(char* error, size_t error_size) {
  int provided = 0;
  int rc = MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
  if (rc != MPI_SUCCESS) return fail(rc, error, error_size);
  if (provided < MPI_THREAD_FUNNELED) {
    snprintf(error, error_size, "the MPI library does not provide MPI_THREAD_FUNNELED");
    return -1;
  }
  rc = MPI_Comm_dup(MPI_COMM_WORLD, &g_comm);
  if (rc != MPI_SUCCESS) return fail(rc, error, error_size);
  MPI_Comm_set_errhandler(g_comm, MPI_ERRORS_RETURN);
  return 0;
}

static int rank(void) {
  int r = -1;
  MPI_Comm_rank(g_comm, &r);
  return r;
}

static int size(void) {
  int s = 0;
  MPI_Comm_size(g_comm, &s);
  return s;
}

/* Frees the sends MPI has delivered; returns how many are still in flight. */
static int progress(void) {
  int in_flight = 0;
  struct pending_send** link = &g_sends;
  while (*link != NULL) {
    struct pending_send* send = *link;
    int done = 0;
    MPI_Test(&send->request, &done, MPI_STATUS_IGNORE);
    if (done) {
      *link = send->next;
      free(send->buffer);
      free(send);
    } else {
      ++in_flight;
      link = &send->next;
    }
  }
  return in_flight;
}

static int send_bytes(int destination, int tag, const void* data, size_t bytes, char* error, size_t error_size) {
  if (bytes > (size_t)INT_MAX) {
    snprintf(error, error_size, "message of %zu bytes is larger than one MPI send can carry", bytes);
    return -1;
  }
  struct pending_send* send = malloc(sizeof *send);
  void* copy = malloc(bytes > 0 ? bytes : 1);
  if (send == NULL || copy == NULL) {
    free(send);
    free(copy);
    snprintf(error, error_size, "out of memory for a message of %zu bytes", bytes);
    return -1;
  }
  if (bytes > 0) memcpy(copy, data, bytes);
  send->buffer = copy;
  int rc = MPI_Isend(copy, (int)bytes, MPI_BYTE, destination, tag, g_comm, &send->request);
  if (rc != MPI_SUCCESS) {
    free(copy);
    free(send);
    return fail(rc, error, error_size);
  }
  send->next = g_sends;
  g_sends = send;
  progress();
  return 0;
}

static int probe(int* source, int* tag, size_t* bytes) {
  progress();
  int flag = 0;
  MPI_Status status;
  if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, g_comm, &flag, &status) != MPI_SUCCESS || !flag) return 0;
  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  *source = status.MPI_SOURCE;
  *tag = status.MPI_TAG;
  *bytes = (size_t)count;
  return 1;
}

static int receive(int source, int tag, void* buffer, size_t bytes, char* error, size_t error_size) {
  int rc = MPI_Recv(buffer, (int)bytes, MPI_BYTE, source, tag, g_comm, MPI_STATUS_IGNORE);
  return rc == MPI_SUCCESS ? 0 : fail(rc, error, error_size);
}

/* Waits, sleeping between tests, until `request` completes or the deadline passes. */
static int wait_until(MPI_Request* request, double deadline) {
  int done = 0;
  for (;;) {
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return 0;
    if (MPI_Wtime() > deadline) return -1;
    struct timespec pause = {0, 200000};
    nanosleep(&pause, NULL);
  }
}

static int finish(double timeout_seconds) {
  const double deadline = MPI_Wtime() + timeout_seconds;
  while (progress() > 0) {
    if (MPI_Wtime() > deadline) return -1;
    struct timespec pause = {0, 200000};
    nanosleep(&pause, NULL);
  }
  /* MPI_Finalize is not a barrier in Open MPI: without one, a worker that exits first
   * (with 130 after a stop) makes the launcher kill rank 0 while it commits. */
  MPI_Request barrier;
  if (MPI_Ibarrier(g_comm, &barrier) != MPI_SUCCESS || wait_until(&barrier, deadline) != 0) return -1;
  MPI_Comm_free(&g_comm);
  MPI_Finalize();
  return 0;
}

static const struct ctrlsweep_mpi_api g_api = {
    CTRLSWEEP_MPI_API_VERSION, start, rank, size, send_bytes, progress, probe, receive, finish,
};

__attribute__((visibility("default"))) const struct ctrlsweep_mpi_api* ctrlsweep_mpi_get_api(void) { return &g_api; }
