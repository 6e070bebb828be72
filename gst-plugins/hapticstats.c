/* hapticstats.c: the 'haptic-stats' element message of hapticsink
 * (docs/haptics.md, "haptic-stats message") from the servo runtime's
 * figures. */
#include "hapticstats.h"

GstStructure *
sr_haptic_stats_structure (const SrServoStats * st)
{
  GstStructure *s = gst_structure_new ("haptic-stats",
      "rate", G_TYPE_DOUBLE, st->rate,
      "ticks", G_TYPE_UINT64, st->ticks,
      "missed-deadlines", G_TYPE_UINT64, st->missed,
      "skipped-deadlines", G_TYPE_UINT64, st->skipped,
      "late-fraction", G_TYPE_DOUBLE, st->late_fraction,
      "max-lateness", G_TYPE_DOUBLE, st->max_lateness_us,
      "peak-force", G_TYPE_DOUBLE, st->peak_force,
      "contact", G_TYPE_BOOLEAN, st->contact,
      "frozen", G_TYPE_BOOLEAN, st->frozen,
      "final", G_TYPE_BOOLEAN, st->final,
      "eos", G_TYPE_BOOLEAN, st->eos,
      "dropped-log-rows", G_TYPE_UINT64, st->dropped_log_rows,
      "realtime", G_TYPE_BOOLEAN, st->realtime,
      "priority", G_TYPE_INT, st->priority,
      "io-stalled", G_TYPE_BOOLEAN, st->io_stalled,
      "latency-frames", G_TYPE_UINT, st->latency_frames,
      "latency-median", G_TYPE_DOUBLE, st->latency_median_ms,
      "latency-p95", G_TYPE_DOUBLE, st->latency_p95_ms,
      "latency-max", G_TYPE_DOUBLE, st->latency_max_ms,
      "total-latency-frames", G_TYPE_UINT64, st->total_latency_frames,
      "total-latency-median", G_TYPE_DOUBLE, st->total_latency_median_ms,
      "total-latency-p95", G_TYPE_DOUBLE, st->total_latency_p95_ms, NULL);
  return s;
}
