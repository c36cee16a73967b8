"""The flat-array format that the batch simulator's encoder, kernel and API share.

A seat, a pulse piece, an event and a run's figures each travel as a row of floats, so
that numba compiles one kernel for every seat law and pulse shape; the integer constants
below name the columns of those rows.  numba reads module-level integers as compile-time
constants, so the compiled code indexes the rows as fast as with literals.
"""

# seat vector: a header, then (kind, coefficient, offset) per backbone term
S_NTERMS, S_HYST, S_K, S_SLACK, S_ZETA, S_XD, S_XB, S_XBOT = 0, 1, 2, 3, 4, 5, 6, 7
S_TERMS = 8
LINEAR, RAMP, STEP = 0, 1, 2

# piece columns: a(t) = c0 + c1·t + A·sin(Ω·t + φ) on [t0, t1]; slot of Ω; component
P_T0, P_T1, P_C0, P_C1, P_A, P_OM, P_PHI, P_SLOT, P_COMP = 0, 1, 2, 3, 4, 5, 6, 7, 8
P_COLS = 9

# event kinds
EV_SWITCH, EV_UNLOAD, EV_BREAK, EV_RELOAD, EV_TURN, EV_FMAX, EV_SPINE = 0, 1, 2, 3, 4, 5, 6

# outputs per run
O_PEAK, O_TPEAK, O_STROKE, O_TSTROKE, O_BROKE, O_BOTTOMED = 0, 1, 2, 3, 4, 5
O_POST, O_DRI, O_STATUS, O_TEND, O_MODES = 6, 7, 8, 9, 10
N_OUT = 11
STATUS_OK, STATUS_STALLED, STATUS_CHATTER = 0, 1, 2
