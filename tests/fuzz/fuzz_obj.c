/* fuzz_obj.c: libFuzzer target for the OBJ reader (core/io/obj.c). */
#include <stdint.h>
#include <stddef.h>

#include "fuzz_common.h"
#include "io/obj.h"

int
LLVMFuzzerTestOneInput (const uint8_t * data, size_t size)
{
  SrMesh m;
  char err[256];
  if (sr_obj_parse (data, size, &m, err, sizeof (err)) == SR_IO_OK) {
    fuzz_check_mesh (&m);
    fuzz_grid (&m);
    if (m.n_vertices == 0)
      abort ();
    sr_mesh_clear (&m);
  } else if (m.v || m.tri || err[0] == 0) {
    abort ();
  }
  return 0;
}
