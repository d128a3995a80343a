"""Where every reference series comes from: the one place the public sources, their pinned
commits and the pins of the converted values are written.

A :class:`Series` names the file it becomes (``name``, in the project's CSV layout: ``#``
provenance lines, a header row, the rows in source order), the upstream file (repository,
commit, path), how that file is read (a reader from :mod:`sphbc.reference.convert`), the
units, the licence as the source states it, and ``sha256``, the checksum of the converted
values (:func:`~sphbc.reference.convert.values_sha256`).  A download whose values do not
give that checksum is refused.  ``sha256=None`` marks a series named for later work whose
values were not yet pinned: ``sphbc reference fetch`` refuses it until
``python studies/check_reference_pins.py NAME`` (on a machine with network access) prints
the value to record here.

Every pin below was checked by hand against the stored snapshot of its repository; the
checksums were computed from the values read there.  ``studies/check_reference_pins.py``
re-checks them all where the network is reachable.
"""
from dataclasses import dataclass, replace
from urllib.parse import quote

from .convert import CsvColumns, PySPHBlock, Table

# the raw-file address of a repository's file at a commit; SPHBC_REFERENCE_MIRROR replaces
# the part before the repository name (a mirror, or the tests' loopback server)
RAW_BASE = "https://raw.githubusercontent.com"

LICENCES = {
    "trixi-framework/TrixiParticles.jl": "MIT (the repository's LICENSE.md)",
    "pypr/pysph": "BSD 3-clause (the repository's LICENSE.txt)",
    "TNL-Project/TNL-SPH": "MIT (the repository's LICENSE)",
    "tumaer/jax-sph": "MIT (the repository's LICENSE)",
    "sanguinariojoe/aquagpusph": "GPL-3.0-or-later (AQUAgpusph's source headers)",
}


@dataclass(frozen=True)
class Series:
    name: str        # the file written, e.g. buchner2002_P1.csv
    title: str       # what the series is, with its publication
    repo: str        # owner/name of the public repository holding it
    commit: str      # the pinned commit (40 hex digits)
    path: str        # the file's path in that repository
    reader: object   # a reader of sphbc.reference.convert
    units: str       # the columns' units and non-dimensionalisation
    note: str = ""   # anything a user should know (how it was obtained, caveats)
    sha256: str = None  # values_sha256 of the converted values (PINS); None: not pinned

    @property
    def columns(self):
        return self.reader.columns

    @property
    def licence(self):
        return LICENCES[self.repo]

    def url(self, base=RAW_BASE):
        return f"{base.rstrip('/')}/{self.repo}/{self.commit}/{quote(self.path)}"


TRIXI = "trixi-framework/TrixiParticles.jl"
TRIXI_PIN = "9c25aa60107edda22d28dfb43e470a127a589ad5"  # the last commit with Buchner's files
TRIXI_DIR = "validation/dam_break_2d/"
PYSPH = "pypr/pysph"
PYSPH_PIN = "a57e6534aff39018f18e30066252ac1a8ca8ae50"
PYSPH_DATA = "pysph/examples/db_exp_data.py"
TNL = "TNL-Project/TNL-SPH"
TNL_PIN = "0c3d51fc296a73c9887961fec85a6f5fcd6c9877"
TNL_DIR = "examples/resources/damBreak2D/damBreak2D_experimentalDataLobovsky2014/"
JAXSPH = "tumaer/jax-sph"
JAXSPH_PIN = "808f87489e2d4d1f39efa69709fda45118d8f7f3"
AQUA = "sanguinariojoe/aquagpusph"
AQUA_PIN = "8f61634796cb129ef5f976fa7b1d248cb3c87bee"

DAMBREAK_UNITS = "t_nd = t sqrt(g/H), p_nd = p/(rho g H)"
SURGE_UNITS = "T = t sqrt(2g/a), Z = x/a (a the initial column width)"
DIGITISED = "digitised from the publication's plots by the repository's authors"


def _buchner(sensor):
    return Series(
        f"buchner2002_{sensor}.csv",
        f"Buchner (2002) PhD thesis, TU Delft: 2-D dam-break wall pressure, sensor {sensor}",
        TRIXI, TRIXI_PIN, f"{TRIXI_DIR}exp_pressure_sensor_{sensor}.csv",
        CsvColumns((("time", "t_nd"), (sensor, "p_nd"))),
        f"{DAMBREAK_UNITS}, H = 0.6 m",
        note=f"{DIGITISED}; deleted upstream after this commit")


def _marrone(sensor):
    return Series(
        f"marrone2011_deltaSPH_{sensor}.csv",
        f"Marrone et al. (2011) CMAME 200:1526: delta-SPH wall pressure at {sensor} "
        "(Buchner's geometry), with the experiment's curve as resampled there",
        TRIXI, TRIXI_PIN, f"{TRIXI_DIR}sim_pressure_sensor_{sensor}.csv",
        CsvColumns((("time", "t_nd"), ("exp", "p_exp"), ("h40", "p_H_dx40"),
                    ("h80", "p_H_dx80"), ("h320", "p_H_dx320"))),
        f"{DAMBREAK_UNITS}, H = 0.6 m; h40/h80/h320 read as H/dx",
        note=f"{DIGITISED}; deleted upstream after this commit")


def _decourcy(sensor, commit):
    return Series(
        f"decourcy2024_SPH_{sensor}.csv",
        f"De Courcy et al. (2024) CMAME 420:116700: incompressible delta-SPH wall pressure "
        f"at {sensor} (numerical, Lobovsky's sensor heights scaled to H = 0.6 m)",
        TRIXI, commit, f"{TRIXI_DIR}decourcy_pressure_sensor_{sensor}.csv",
        CsvColumns((("time", "t_nd"), (sensor, "p_nd"))),
        f"{DAMBREAK_UNITS}, H = 0.6 m", note=DIGITISED)


def _pysph(name, title, variable, columns, units, note=DIGITISED):
    return Series(name, title, PYSPH, PYSPH_PIN, PYSPH_DATA, PySPHBlock(variable, columns),
                  units, note=note)


LOBOVSKY_SENSORS = {"1": ("5", 3), "2": ("4", 15), "2L": ("3", None), "3": ("2", 30),
                    "4": ("1", 80)}  # sensor: (TNL-SPH file number, height in mm)


def _lobovsky(sensor):
    number, height = LOBOVSKY_SENSORS[sensor]
    where = f"{height} mm above the floor" if height else "height not given upstream"
    return Series(
        f"lobovsky2014_H300_sensor{sensor}.csv",
        f"Lobovsky et al. (2014) J. Fluids Struct. 48:407: H = 300 mm dam break, right-wall "
        f"pressure, sensor {sensor} ({where}), one measured event (their Fig. 18, event 5)",
        TNL, TNL_PIN, f"{TNL_DIR}pressure/Fig18_peak_event_5_sensors_{number}.dat",
        Table(("t_nd", "p_nd"), skip=1), f"{DAMBREAK_UNITS}, H = 0.3 m",
        note="a measured series sampled at about 20 kHz")


WATER_LEVELS = {"H1_2": 0.300, "H2_3": 0.865, "H2_4": 0.865, "H3_3": 1.114, "H3_4": 1.114,
                "H4_4": 1.3625, "H4_5": 1.3625}  # file suffix: gauge x [m]


def _water_level(gauge):
    return Series(
        f"lobovsky2014_H300_waterlevel_{gauge}.csv",
        f"Lobovsky et al. (2014): H = 300 mm dam break, water level at gauge "
        f"{gauge.split('_')[0]} (x = {WATER_LEVELS[gauge]} m; their Fig. 16)",
        TNL, TNL_PIN, f"{TNL_DIR}waterLevel/Fig16_WaterLevels_{gauge}.dat",
        Table(("t_nd", "h_nd"), skip=1), "t_nd = t sqrt(g/H), h_nd = h/H, H = 0.3 m")


GHIA_RE = ("100", "400", "1000", "3200", "5000", "7500", "10,000")


def _ghia(velocity, along, table):
    columns = ((along, along),) + tuple((re_, "Re" + re_.replace(",", "")) for re_ in GHIA_RE)
    return Series(
        f"ghia1982_cavity_{velocity}_{'vertical' if along == 'y' else 'horizontal'}"
        "_centreline.csv",
        f"Ghia, Ghia & Shin (1982) J. Comput. Phys. 48:387, Table {table}: lid-driven cavity, "
        f"{velocity} on the {'vertical' if along == 'y' else 'horizontal'} centreline, "
        "129 x 129 grid, steady",
        JAXSPH, JAXSPH_PIN, f"validation/ref/ldc_data_{velocity}_vel.csv",
        CsvColumns(columns, skip=1, decimal_comma=True),
        "lengths / cavity side, velocities / lid speed; Re = U L / nu",
        note="transcribed from the paper's table by the repository's authors; two entries are "
        "suspected misprints in every transcription (u: Re3200 at y = 0.4531, Re10000 at "
        "y = 0.5)" if velocity == "u" else
        "transcribed from the paper's table by the repository's authors")


_SERIES = (
    _buchner("P1"),
    _buchner("P2"),
    _marrone("P1"),
    _marrone("P2"),
    _decourcy("P1", "184e529643d4133e3a28bbcf96082a7c617cd31f"),
    _decourcy("P2", "62ac80f987a990fd96521fd2584df70d1974bb1a"),
    _decourcy("P3", "62ac80f987a990fd96521fd2584df70d1974bb1a"),
    _decourcy("P4", "62ac80f987a990fd96521fd2584df70d1974bb1a"),
    Series("martin_moyce1952_surge_trixi.csv",
           "Martin & Moyce (1952) Phil. Trans. R. Soc. A 244:312: surge front of a collapsing "
           "column", TRIXI, TRIXI_PIN, f"{TRIXI_DIR}exp_surge_front.csv",
           CsvColumns((("time", "time"), ("surge_front", "surge_front"))),
           "not stated upstream; read as time = t sqrt(g/a), surge_front = x/a",
           note=DIGITISED),
    *(_lobovsky(s) for s in LOBOVSKY_SENSORS),
    *(_water_level(g) for g in WATER_LEVELS),
    _pysph("buchner2002_P1_pysph.csv", "Buchner (2002): dam-break wall pressure at P1, "
           "digitised independently by the PySPH authors", "buchner_exp_data",
           ("t_nd", "p_nd"), DAMBREAK_UNITS + ", H = 0.6 m",
           DIGITISED + "; PySPH's comment says t sqrt(2g/H), its impact time matches "
           "t sqrt(g/H)"),
    *(_pysph(f"lobovsky2014_H300_sensor{k}_pysph_digitized.csv",
             f"Lobovsky et al. (2014): wall pressure at {h} mm, digitised by the PySPH "
             "authors", f"lobovsky_exp_data_p{k}", ("t_nd", "p_nd"),
             DAMBREAK_UNITS + ", H = 0.3 m")
      for k, h in (("1", 3), ("3", 30), ("4", 80))),
    _pysph("martin_moyce1952_surge_a1p125in.csv", "Martin & Moyce (1952): surge front, "
           "n^2 = 2, a = 1.125 in (their Fig. 3)", "mm_data_1", ("T", "Z"), SURGE_UNITS),
    _pysph("martin_moyce1952_surge_a2p25in.csv", "Martin & Moyce (1952): surge front, "
           "n^2 = 2, a = 2.25 in (their Fig. 3)", "mm_data_2", ("T", "Z"), SURGE_UNITS),
    _pysph("koshizuka_oka1996_surge_exp.csv", "Koshizuka & Oka (1996) Nucl. Sci. Eng. "
           "123:421: experimental surge front (column L wide, 2L high)", "ko_data",
           ("T", "Z"), "T = t sqrt(2g/L), Z = x/L"),
    _pysph("koshizuka_oka1996_surge_MPS.csv", "Koshizuka & Oka (1996): MPS surge front "
           "(numerical)", "ko_mps_data", ("T", "Z"), "T = t sqrt(2g/L), Z = x/L"),
    _ghia("u", "y", "I"),
    _ghia("v", "x", "II"),
    Series("spheric_test6_moving_square_Re100.csv",
           "SPHERIC benchmark 6: square moving in a box, Re = 100, drag coefficient "
           "(pressure and viscous parts) of a finite-difference reference solution",
           AQUA, AQUA_PIN,
           "examples/2D/spheric_testcase6_movingsquare/src/templates/Force_Re100.dat",
           Table(("t", "Cd_p", "Cd_v"), skip="ZONE"),
           "t in D/U; Cd = F_x / (0.5 rho U^2 D) per unit span, positive opposing the motion",
           note="distributed with AQUAgpusph's example, which labels it FDM"),
    Series("spheric_test6_moving_square_motion.csv",
           "SPHERIC benchmark 6: the square's prescribed motion (rest to U = 1 along +x)",
           AQUA, AQUA_PIN,
           "examples/2D/spheric_testcase6_movingsquare/src/templates/Motion_Body.dat",
           Table(("t", "acc", "vel", "displ"), skip="ZONE"),
           "t in D/U, acc in U^2/D, vel in U, displ = square-centre x in D (starts at 1.5)"),
    Series("spheric_test10_lateral_water_1x.csv",
           "SPHERIC benchmark 10 (Souto-Iglesias & Botia-Vera): sloshing tank, lateral "
           "water impact at 1x, measured sensor pressure and the tank's roll angle",
           AQUA, "59a5b929da5104d97bac7bebb0ffb017067f5e63",
           "examples/2D/spheric_testcase10_waveimpact/cMake/lateral_water_1x.txt",
           Table(("t_s", "p_mbar", "roll_deg"), skip=1),
           "t in s, p in mbar, roll angle in degrees (column meaning as AQUAgpusph's "
           "example reads it; not yet checked against the file)",
           note="not pinned: the file is not in the stored snapshot this registry was checked "
           "against; its column count is unverified"),
)


# values_sha256 of each series' converted values, computed from the values read at the
# pinned sources
PINS = {
    "buchner2002_P1.csv":
        "3b8f56b43574589f25a30a9b57d22f89720ffae225f2fd61a78181627a0bcffc",
    "buchner2002_P2.csv":
        "5db075d8de4a909dd2eb475ddd5cd473c93cb910fceecc5e54ca23c8f6272ad9",
    "marrone2011_deltaSPH_P1.csv":
        "37a2dbdc3e34104efda7d66e3255f296fe507262487dd411d300189bbb6ace01",
    "marrone2011_deltaSPH_P2.csv":
        "b4194b1450e764c76f2a9d5c4b4fb415edbaaf217731794bdb3019376ef5fbf1",
    "decourcy2024_SPH_P1.csv":
        "b1dcd0e4a69d16cd6e6c94ffce8f1793bc578428ad93c195d55f75b7b6456f71",
    "decourcy2024_SPH_P2.csv":
        "a42b30d9995989c140741fd13b67996857426188b77808f29a966d9bdaf7d525",
    "decourcy2024_SPH_P3.csv":
        "c2f30dac1cb1786454aa70e253cb800c21827559ce7464d55a485c6294e36ffb",
    "decourcy2024_SPH_P4.csv":
        "23c887b08d0f0296803ab130d6e9714c596bba611e697bccb71b03d47d174615",
    "martin_moyce1952_surge_trixi.csv":
        "ebb089a149f60b88a6c753b6e56e37ffd21006a7bcdef45e6a29f70325b500e6",
    "lobovsky2014_H300_sensor1.csv":
        "5a603ba23ab7a3b85e01ee84701fd501f2c2af6dc6a74f7aad3fb993b7dd8c0d",
    "lobovsky2014_H300_sensor2.csv":
        "27b1642e75e6b52926b3280a3fc41b7a03038d98888917e272e4ffdf46eb1129",
    "lobovsky2014_H300_sensor2L.csv":
        "bb99402e8070cec271131a1ddce885284394d2d7b2e33ac333ecf9170ca31511",
    "lobovsky2014_H300_sensor3.csv":
        "70c486ec5fc244f86a967676ad51718666232c2731e77ed7e5a2562bdfc38474",
    "lobovsky2014_H300_sensor4.csv":
        "7c8709ac22909bd84255776e5b8a85670e00336cc0fc7a56fefe3f7cfb0988c9",
    "lobovsky2014_H300_waterlevel_H1_2.csv":
        "e516891cbe52c54666c88a5cd3d890a5de2b1ee6e6c42a283df280a6defb95a1",
    "lobovsky2014_H300_waterlevel_H2_3.csv":
        "48010ed6e86fb679b6d40ad8f47ac23a6909c67500049af4bb10c3397a8d6e95",
    "lobovsky2014_H300_waterlevel_H2_4.csv":
        "d717580df1ddddcfe88d49f8bc556fcb29a015c5c8212610062c63864b74aeeb",
    "lobovsky2014_H300_waterlevel_H3_3.csv":
        "848bcd80fd87fa90b9e56a268a52934bd278cd71378416ee3d50f1089a41f3ad",
    "lobovsky2014_H300_waterlevel_H3_4.csv":
        "6c794a86a601d5731d170c9c57132fdc1a44fc5fb47b31a24c810f7dc27c604e",
    "lobovsky2014_H300_waterlevel_H4_4.csv":
        "d015ec7de00c38530ad1e8f233f4b010cb9f44db7fa71d249695950084bcf34d",
    "lobovsky2014_H300_waterlevel_H4_5.csv":
        "aa8dfb78a749826854eca4b57e2203a1468438dd1bef264a38977ba67451427c",
    "buchner2002_P1_pysph.csv":
        "004ecce6399f117b78741c36a76f0e666e1aef3fc4a6bfd00173728cd462677f",
    "lobovsky2014_H300_sensor1_pysph_digitized.csv":
        "3c4c2b096d4f671fade4270e460c96c658757278a63218273106b0dd8342be9d",
    "lobovsky2014_H300_sensor3_pysph_digitized.csv":
        "a1e472214604ab4242090b12e0c359cd84eaf150a7a6836bdaf763388f296d6f",
    "lobovsky2014_H300_sensor4_pysph_digitized.csv":
        "9dbb6883d4027af86aff8289aee58ced4ee46302b69c227bcd3d23d5590cdd0a",
    "martin_moyce1952_surge_a1p125in.csv":
        "eb3475dfe3e665f767c55affa67577080d4dc09efdb1e049d612993d6c1d4b64",
    "martin_moyce1952_surge_a2p25in.csv":
        "0665121d6dc8a8188a3135a5467ac5187839b3d6f61f0b201492306da275098a",
    "koshizuka_oka1996_surge_exp.csv":
        "d06baec1dbe00b288b461558a9cf03b40127cc5f71a93f8fed4b0ab176bfbc08",
    "koshizuka_oka1996_surge_MPS.csv":
        "8fd690ceff139f3e33acf8979025a1d61141d3f42e9d65572dd4db488473e19a",
    "ghia1982_cavity_u_vertical_centreline.csv":
        "36e2f509113c2dd4200008671161079d0ef48e2e130b566c96570ceea5e9bc6b",
    "ghia1982_cavity_v_horizontal_centreline.csv":
        "299f655ae3562cbcca86688c877e19461de9fa35ba191d1912c49d6d537acd80",
    "spheric_test6_moving_square_Re100.csv":
        "abd549b3a477d1aa603d13f85b26d8626f439b8b75e128f3afd1c647445e88f6",
    "spheric_test6_moving_square_motion.csv":
        "812124c13881d39eb1a977da84c948e384e8b3751d4049e5dddfb6d3c5c9dab3",
}

SERIES = tuple(replace(s, sha256=PINS.get(s.name)) for s in _SERIES)
BY_NAME = {s.name: s for s in SERIES}
