/* common/fftw_lock.h: FFTW's planner is not reentrant; every core module that
 * creates or destroys an FFTW plan brackets the call with these. */
#ifndef SR_FFTW_LOCK_H
#define SR_FFTW_LOCK_H

/* Takes the planner lock and sets the thread count of the next plan. */
void sr_fftw_lock (int threads);
void sr_fftw_unlock (void);

#endif
