"""The Python binding against the CLI, to every printed digit: sigma (with
the linearization's facts), a sweep, the PSDs, a Monte Carlo ensemble and a
time history; a bad key or value raises rfbi.Error with the C message.
Run: python3 -m unittest discover -s python (RFBI_BIN names the CLI)."""
import os
import re
import subprocess
import unittest

import rfbi

BIN = os.environ.get("RFBI_BIN", os.path.join(os.path.dirname(__file__), "..", "build", "rfbi"))


def cli(*args):
    return subprocess.run([BIN] + list(args), check=True, capture_output=True,
                          text=True).stdout


def derived(name):
    """A row or column the CLI derives and the binding does not (yet) give:
    the drift ratios r1..rN (d_i / h), the shear coefficients V/W and Vb/W
    and the normalized friction."""
    return name in ("mu_norm", "V/W", "Vb/W") or (name[:1] == "r" and name[1:].isdigit())


def e10(x):
    """A number as the CLI prints it (%.10e; not finite, as n/a: not defined)."""
    return "n/a" if x in (float("inf"), float("-inf")) or x != x else "%.10e" % x


class TestBinding(unittest.TestCase):
    def test_sigma_prints_what_rfbi_sigma_prints(self):
        for keys in ({}, {"Ts": 0.8, "mu": 0.04}, {"base": "fixed", "N": 3, "xi": 0.05},
                     {"mu": "0.1517204"}, {"mu": "1e-300"}, {"mu": 0.2}):
            args = ["%s=%s" % (k, v) for k, v in keys.items()]
            want = [l for l in cli("sigma", *args, "--format", "csv").splitlines()[1:]
                    if not derived(l.split(",")[0])]
            got = rfbi.sigma(**keys)
            lines = []
            for name, value in got.items():
                if name in ("iterations", "locked"):
                    lines.append("%s,%d" % (name, int(value)))
                else:
                    lines.append("%s,%s" % (name, e10(value)))
            self.assertEqual(lines, want, keys)

    def test_hostile_values_are_refused_with_the_cli_s_words(self):
        # issue #27: the binding refuses what the CLI refuses, with the same
        # message (the CLI's line ends with the library's)
        cases = [{"Ts": "1e999"}, {"mu": "5e-324"}, {"Tb": "3e5"}, {"G0": "1e308"},
                 {"alpha": "1e-300"}, {"Ts": "nan"}, {"base": "fixed", "mu": "0.05"},
                 {"samples": "20"}, {"xi": "1e-12", "xi_b": "0", "xi_e": "1e-12"}]
        for keys in cases:
            args = ["%s=%s" % (k, v) for k, v in keys.items()]
            p = subprocess.run([BIN, "sigma"] + args, capture_output=True, text=True)
            self.assertNotEqual(p.returncode, 0, keys)
            with self.assertRaises(rfbi.Error) as cm:
                rfbi.sigma(**keys)
            msg = str(cm.exception)
            self.assertTrue(msg, keys)
            cli_line = p.stderr.strip().splitlines()[-1]
            if p.returncode == 2:  # an input error: the library's words end the CLI's line
                # (the user each names, "rfbi sigma" or "rfbi_sigma", and the source, aside)
                norm = lambda t: re.sub(r"not used by [^:]*:", "not used:",
                                        re.sub(r"^(rfbi_config_set|command line): ", "", t))
                self.assertTrue(norm(cli_line).endswith(norm(msg)), (keys, cli_line, msg))
            else:  # a numerical one: the same cause
                self.assertIn("ill-conditioned", cli_line)
                self.assertIn("ill-conditioned", msg)

    def test_a_sweep_gives_the_cli_s_rows(self):
        want = cli("sigma", "Ts=0.2:0.6:0.2", "--format", "csv").splitlines()
        head = want[0].split(",")
        rows = rfbi.sweep("Ts", [0.2, 0.4, 0.6])
        for line, row in zip(want[1:], rows):
            cells = line.split(",")
            self.assertEqual(float(cells[0]), row["Ts"])
            keep = [i for i, h in enumerate(head) if i > 0 and not derived(h)]
            self.assertEqual([cells[i] for i in keep], [e10(row[head[i]]) for i in keep])

    def test_psd_rows_are_the_cli_s(self):
        want = cli("psd", "fmin=0.5", "fmax=1.5", "points=3", "mu=0.05", "--format",
                   "csv").splitlines()
        head = want[0].split(",")
        for line in want[1:]:
            cells = line.split(",")
            got = rfbi.psd(float(cells[0]), mu=0.05)
            names = ["input"] + [h[2:h.index("[")] for h in head[2:]]  # S_y1[m^2/Hz] -> y1
            self.assertEqual(cells[1:], [e10(got[n]) for n in names])

    def test_montecarlo_gives_the_cli_s_statistics(self):
        keys = {"mu": 0.05, "samples": 12, "duration": 3}
        want = cli("montecarlo", *["%s=%s" % kv for kv in keys.items()], "--format",
                   "csv").splitlines()[1:]
        got = rfbi.montecarlo(**keys)
        for line in want:
            cells = line.split(",")
            if derived(cells[0]):
                continue
            mc, lo, hi, el = got[cells[0]]
            self.assertEqual(cells[1:5], [e10(mc), e10(lo), e10(hi), e10(el)])

    def test_a_time_history_gives_the_cli_s_rows(self):
        keys = {"record": "sample", "mu": 0.05, "duration": 2}
        lines = [l for l in cli("timehist", *["%s=%s" % kv for kv in keys.items()]).splitlines()
                 if not l.startswith("#")]
        head = lines[0].split(",")
        got = rfbi.timehist(**keys)
        self.assertEqual(len(got["t"]), len(lines) - 1)
        for i in (0, 57, len(lines) - 2):
            cells = lines[i + 1].split(",")
            self.assertEqual(cells[0], "%.6f" % got["t"][i])
            for h, c in zip(head[1:], cells[1:]):
                if h in got:
                    self.assertEqual(c, e10(got[h][i]), h)

    def test_a_bad_key_or_value_raises_with_the_c_message(self):
        with self.assertRaises(rfbi.Error) as e:
            rfbi.sigma(Ts="abc")
        self.assertIn("key 'Ts'", str(e.exception))
        with self.assertRaises(rfbi.Error) as e:
            rfbi.sigma(nokey=1)
        self.assertIn("unknown key 'nokey'", str(e.exception))
        with self.assertRaises(rfbi.Error) as e:
            rfbi.montecarlo(samples=12)
        self.assertIn("needs mu=", str(e.exception))


if __name__ == "__main__":
    unittest.main()
