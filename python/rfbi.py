"""rfbi from Python: the stochastic response of N-story shear buildings on
resilient-friction base isolators, through ctypes over librfbi.so (rfbi.h).

    import rfbi
    s = rfbi.sigma(Ts=0.8, mu=0.04)           # {'y1': ..., 'ab': ..., 'xi_e': ...}
    rows = rfbi.sweep("Ts", [0.2, 0.4, 0.6])  # one dict per point
    f, phi = rfbi.psd(1.0, Ts=0.5)            # {'input': Phi_g, 'y5': ...} at 1 Hz
    mc = rfbi.montecarlo(mu=0.05, samples=50) # {'y5': (sigma_mc, lo, hi, sigma_el), ...}
    t = rfbi.timehist(record="sample", mu=0.05, duration=5)  # {'t': [...], 'ag': [...], 'y5': [...]}

Keys are the CLI's (`rfbi sigma --help`), given as keyword arguments; values
are passed as the text the command line would take (a float as repr, so no
digit is lost).  Errors raise rfbi.Error with the C message.  The library is
$RFBI_LIB, else the build tree's build/librfbi.so.X.Y.Z beside this
folder, else the installed librfbi.so (the system's loader).
"""
import ctypes
import glob
import ctypes.util
import os

__all__ = ["Error", "sigma", "sweep", "psd", "montecarlo", "timehist", "version"]


class Error(Exception):
    """A bad key or value, or a numerical failure, with rfbi's message."""


def _load():
    here = os.path.dirname(os.path.abspath(__file__))
    # the build tree's library, whatever its version (librfbi.so.X.Y.Z)
    built = sorted(glob.glob(os.path.join(here, "..", "build", "librfbi.so.*.*.*")))
    for path in [os.environ.get("RFBI_LIB")] + built[-1:] + [ctypes.util.find_library("rfbi")]:
        if path and (os.path.exists(path) or not os.path.dirname(path)):
            try:
                return ctypes.CDLL(path)
            except OSError:
                continue
    raise ImportError("librfbi.so not found: build it (make), install it, or set RFBI_LIB")


_lib = _load()
_c = ctypes.c_void_p
_lib.rfbi_version.restype = ctypes.c_char_p
_lib.rfbi_strerror.restype = ctypes.c_char_p
_lib.rfbi_config_alloc.argtypes = [ctypes.POINTER(_c)]
_lib.rfbi_config_free.argtypes = [_c]
_lib.rfbi_config_set.argtypes = [_c, ctypes.c_char_p, ctypes.c_char_p]
_lib.rfbi_config_error.argtypes = [_c]
_lib.rfbi_config_error.restype = ctypes.c_char_p
_lib.rfbi_output_count.argtypes = [_c, ctypes.POINTER(ctypes.c_size_t)]
_lib.rfbi_output_name.argtypes = [_c, ctypes.c_size_t, ctypes.c_char_p, ctypes.c_size_t,
                                  ctypes.POINTER(ctypes.c_char_p)]
_dp = ctypes.POINTER(ctypes.c_double)
_lib.rfbi_sigma.argtypes = [_c, _dp, ctypes.c_size_t]
_lib.rfbi_linearization.argtypes = [_c, _dp, ctypes.POINTER(ctypes.c_uint),
                                    ctypes.POINTER(ctypes.c_int), _dp]
_lib.rfbi_psd.argtypes = [_c, ctypes.c_double, _dp, ctypes.c_size_t]
_lib.rfbi_montecarlo.argtypes = [_c, _dp, ctypes.c_size_t]
_lib.rfbi_timehist.argtypes = [_c, ctypes.POINTER(_dp), ctypes.POINTER(ctypes.c_size_t),
                               ctypes.POINTER(ctypes.c_size_t)]
_lib.rfbi_free.argtypes = [_c]


def version():
    """The library's version (git describe at build)."""
    return _lib.rfbi_version().decode()


def _text(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return ",".join(_text(x) for x in v)
    return str(v)


class _Config:
    def __init__(self, keys):
        self.p = _c()
        self._check(_lib.rfbi_config_alloc(ctypes.byref(self.p)))
        for k, v in keys.items():
            self._check(_lib.rfbi_config_set(self.p, k.encode(), _text(v).encode()))

    def _check(self, st):
        if st != 0:
            msg = _lib.rfbi_config_error(self.p).decode() if self.p else ""
            raise Error(msg or _lib.rfbi_strerror(st).decode())

    def names(self):
        n = ctypes.c_size_t()
        self._check(_lib.rfbi_output_count(self.p, ctypes.byref(n)))
        buf = ctypes.create_string_buffer(32)
        out = []
        for k in range(n.value):
            self._check(_lib.rfbi_output_name(self.p, k, buf, 32, None))
            out.append(buf.value.decode())
        return out

    def close(self):
        _lib.rfbi_config_free(self.p)
        self.p = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def sigma(**keys):
    """The sigma of every output (SI), and xi_e, iterations, locked and
    mu_lock when mu is given: `rfbi sigma KEY=VALUE ...` as a dict."""
    with _Config(keys) as c:
        names = c.names()
        v = (ctypes.c_double * len(names))()
        c._check(_lib.rfbi_sigma(c.p, v, len(names)))
        out = dict(zip(names, v))
        if "mu" in keys:
            xe, mlock = ctypes.c_double(), ctypes.c_double()
            it, lk = ctypes.c_uint(), ctypes.c_int()
            c._check(_lib.rfbi_linearization(c.p, ctypes.byref(xe), ctypes.byref(it),
                                             ctypes.byref(lk), ctypes.byref(mlock)))
            out.update(xi_e=xe.value, iterations=it.value, locked=bool(lk.value),
                       mu_lock=mlock.value)
        return out


def sweep(key, values, **keys):
    """sigma at every value of key, one dict per point (with the key's value);
    a NumPy structured view is yours to make."""
    rows = []
    for x in values:
        k = dict(keys)
        k[key] = x
        row = {key: x}
        row.update(sigma(**k))
        rows.append(row)
    return rows


def psd(f, **keys):
    """The one-sided PSDs at f Hz: 'input' (Phi_g) and every output."""
    with _Config(keys) as c:
        names = c.names()
        row = (ctypes.c_double * (len(names) + 1))()
        c._check(_lib.rfbi_psd(c.p, float(f), row, len(row)))
        out = {"input": row[0]}
        out.update(zip(names, row[1:]))
        return out


def montecarlo(**keys):
    """The Monte Carlo ensemble: per output (sigma_mc, ci_low, ci_high, sigma_el)."""
    with _Config(keys) as c:
        names = c.names()
        st = (ctypes.c_double * (4 * len(names)))()
        c._check(_lib.rfbi_montecarlo(c.p, st, len(st)))
        return {n: tuple(st[4 * k:4 * k + 4]) for k, n in enumerate(names)}


def timehist(**keys):
    """The nonlinear stick-slip history under record= (a file or 'sample'):
    columns 't', 'ag' and every output, as lists."""
    with _Config(keys) as c:
        names = c.names()
        out, rows, cols = _dp(), ctypes.c_size_t(), ctypes.c_size_t()
        c._check(_lib.rfbi_timehist(c.p, ctypes.byref(out), ctypes.byref(rows),
                                    ctypes.byref(cols)))
        try:
            n, m = rows.value, cols.value
            heads = ["t", "ag"] + names
            return {h: [out[i * m + j] for i in range(n)] for j, h in enumerate(heads)}
        finally:
            _lib.rfbi_free(out)
