/* io/fileio.c: whole-file reading and atomic writing (see fileio.h). */
#include "io/fileio.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

SrStatus
sr_io_status (int code)
{
  switch (code) {
    case SR_IO_OK: return SR_OK;
    case SR_IO_ERR_OPEN: return SR_ERR_IO;
    case SR_IO_ERR_FORMAT: return SR_ERR_PROTO;
    case SR_IO_ERR_UNSUPPORTED: return SR_ERR_UNSUPPORTED;
    case SR_IO_ERR_NOMEM: return SR_ERR_NOMEM;
    case SR_IO_ERR_WRITE: return SR_ERR_IO;
    case SR_IO_ERR_ARG: return SR_ERR_ARG;
  }
  return SR_ERR_IO;
}

SrStatus
sr_io_error (SrError * err, int code, const char *msg)
{
  SrStatus st = sr_io_status (code);
  if (st == SR_OK) {
    sr_error_clear (err);
    return st;
  }
  return sr_error_set (err, st, "%s", msg && *msg ? msg : sr_status_name (st));
}

int
sr_io_fail (char *err, size_t errlen, int code, const char *fmt, ...)
{
  if (err && errlen > 0) {
    va_list ap;
    va_start (ap, fmt);
    vsnprintf (err, errlen, fmt, ap);
    va_end (ap);
  }
  return code;
}

int
sr_io_read_file (const char *path, uint8_t ** data, size_t * len,
    char *err, size_t errlen)
{
  struct stat st;
  uint8_t *buf;
  size_t got = 0;
  int fd;

  *data = NULL;
  *len = 0;
  if (!path)
    return sr_io_fail (err, errlen, SR_IO_ERR_ARG, "no file name given");
  fd = open (path, O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    return sr_io_fail (err, errlen, SR_IO_ERR_OPEN, "cannot open '%s': %s",
        path, strerror (errno));
  if (fstat (fd, &st) != 0 || !S_ISREG (st.st_mode)) {
    close (fd);
    return sr_io_fail (err, errlen, SR_IO_ERR_OPEN,
        "'%s' is not a regular file", path);
  }
  if ((uint64_t) st.st_size > SR_IO_MAX_FILE_SIZE) {
    close (fd);
    return sr_io_fail (err, errlen, SR_IO_ERR_UNSUPPORTED,
        "'%s' is larger than the 4 GiB a reader accepts", path);
  }
  buf = malloc ((size_t) st.st_size + 1);
  if (!buf) {
    close (fd);
    return sr_io_fail (err, errlen, SR_IO_ERR_NOMEM,
        "out of memory reading '%s'", path);
  }
  while (got < (size_t) st.st_size) {
    ssize_t r = read (fd, buf + got, (size_t) st.st_size - got);
    if (r < 0 && errno == EINTR)
      continue;
    if (r < 0) {
      int e = errno;
      close (fd);
      free (buf);
      return sr_io_fail (err, errlen, SR_IO_ERR_OPEN, "cannot read '%s': %s",
          path, strerror (e));
    }
    if (r == 0)
      break;                    /* file shrank while reading: parse what came */
    got += (size_t) r;
  }
  close (fd);
  buf[got] = 0;
  *data = buf;
  *len = got;
  return SR_IO_OK;
}

int
sr_io_read_parse (const char *path, SrIoParseFunc parse, void *out,
    char *err, size_t errlen)
{
  uint8_t *buf;
  size_t len;
  int rc = sr_io_read_file (path, &buf, &len, err, errlen);
  if (rc != SR_IO_OK)
    return rc;
  rc = parse (buf, len, out, err, errlen);
  free (buf);
  if (rc != SR_IO_OK && err && errlen > 0) {
    /* "path: message", cut to errlen */
    size_t np = strlen (path), nm = strnlen (err, errlen - 1);
    if (np + 2 < errlen) {
      size_t keep = nm < errlen - 1 - (np + 2) ? nm : errlen - 1 - (np + 2);
      memmove (err + np + 2, err, keep);
      memcpy (err, path, np);
      err[np] = ':';
      err[np + 1] = ' ';
      err[np + 2 + keep] = '\0';
    }
  }
  return rc;
}

int
sr_atomic_file_open (SrAtomicFile * af, const char *path,
    char *err, size_t errlen)
{
  size_t n;
  int fd;
  mode_t um;

  memset (af, 0, sizeof (*af));
  if (!path || !*path)
    return sr_io_fail (err, errlen, SR_IO_ERR_ARG, "no output file name given");
  n = strlen (path);
  af->path = strdup (path);
  af->tmp_path = malloc (n + 16);
  if (!af->path || !af->tmp_path) {
    free (af->path);
    free (af->tmp_path);
    memset (af, 0, sizeof (*af));
    return sr_io_fail (err, errlen, SR_IO_ERR_NOMEM, "out of memory");
  }
  /* Same folder as the destination, so rename() is atomic; the ".tmp-"
   * suffix marks the file as unfinished. */
  snprintf (af->tmp_path, n + 16, "%s.tmp-XXXXXX", path);
  fd = mkstemp (af->tmp_path);
  if (fd < 0) {
    int e = errno;
    free (af->path);
    free (af->tmp_path);
    memset (af, 0, sizeof (*af));
    return sr_io_fail (err, errlen, SR_IO_ERR_WRITE, "cannot create '%s': %s",
        path, strerror (e));
  }
  /* mkstemp makes 0600; give the file the usual 0666 & ~umask. */
  um = umask (0);
  umask (um);
  if (fchmod (fd, 0666 & ~um) != 0) {
    /* not fatal: the file is still ours and readable by us */
  }
  af->fp = fdopen (fd, "wb");
  if (!af->fp) {
    int e = errno;
    close (fd);
    unlink (af->tmp_path);
    free (af->path);
    free (af->tmp_path);
    memset (af, 0, sizeof (*af));
    return sr_io_fail (err, errlen, SR_IO_ERR_WRITE, "cannot write '%s': %s",
        path, strerror (e));
  }
  return SR_IO_OK;
}

static void
sync_parent_dir (const char *path)
{
  char *copy = strdup (path);
  int dfd;

  if (!copy)
    return;
  dfd = open (dirname (copy), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void) fsync (dfd);         /* best effort: makes the rename durable */
    close (dfd);
  }
  free (copy);
}

int
sr_atomic_file_commit (SrAtomicFile * af, char *err, size_t errlen)
{
  int e = 0;
  const char *what = NULL;

  if (!af->fp)
    return sr_io_fail (err, errlen, SR_IO_ERR_ARG, "file is not open");
  if (ferror (af->fp)) {
    what = "write";
    e = EIO;
  } else if (fflush (af->fp) != 0) {
    what = "write";
    e = errno;
  } else if (fsync (fileno (af->fp)) != 0) {
    what = "sync";
    e = errno;
  }
  if (fclose (af->fp) != 0 && !what) {
    what = "close";
    e = errno;
  }
  af->fp = NULL;
  if (!what && rename (af->tmp_path, af->path) != 0) {
    what = "rename onto";
    e = errno;
  }
  if (what) {
    int rc = sr_io_fail (err, errlen, SR_IO_ERR_WRITE, "cannot %s '%s': %s",
        what, af->path, strerror (e));
    unlink (af->tmp_path);
    sr_atomic_file_abort (af);
    return rc;
  }
  sync_parent_dir (af->path);
  free (af->path);
  free (af->tmp_path);
  memset (af, 0, sizeof (*af));
  return SR_IO_OK;
}

void
sr_atomic_file_abort (SrAtomicFile * af)
{
  if (af->fp) {
    fclose (af->fp);
    af->fp = NULL;
    if (af->tmp_path)
      unlink (af->tmp_path);
  }
  free (af->path);
  free (af->tmp_path);
  memset (af, 0, sizeof (*af));
}

int
sr_io_write_file (const char *path, const void *data, size_t len,
    char *err, size_t errlen)
{
  SrAtomicFile af;
  int rc = sr_atomic_file_open (&af, path, err, errlen);

  if (rc != SR_IO_OK)
    return rc;
  if (len > 0 && fwrite (data, 1, len, af.fp) != len) {
    int e = errno;
    sr_atomic_file_abort (&af);
    return sr_io_fail (err, errlen, SR_IO_ERR_WRITE, "cannot write '%s': %s",
        path, strerror (e));
  }
  return sr_atomic_file_commit (&af, err, errlen);
}
