#!/usr/bin/env python3
"""The layer checker's test: in a scratch tree shaped like the repository, a
clean tree passes (exit 0); each planted violation fails it (exit 1) with a
line naming the file, the line and the rule broken; bad usage exits 2.

usage: test_check_layers.py PATH/TO/check_layers.py
"""
import os
import subprocess
import sys
import tempfile

CLEAN = {
    "common/include/htetro/twist.hpp": '#include <stdint.h>\n#include "htetro/scalar_math.hpp"\n',
    "firmware/app/firmware.cpp": '#include "app/firmware.hpp"\n#include "hal/hal.hpp"\n',
    "firmware/avr/main.cpp": '#include <avr/io.h>\n#include "avr/avr_board.hpp"\n',
    "host/base/include/htetro_host/pose.hpp": "#pragma once\n",
    "host/link/include/htetro_host/link_client.hpp": '#include "htetro_host/pose.hpp"\n',
    "host/tracking/include/htetro_host/runner.hpp": '#include "htetro_host/link_client.hpp"\n'
                                                    '#include "htetro_sim/sim_robot.hpp"\n',
    "host/cli/include/htetro_host/cli.hpp": '#include "htetro_host/runner.hpp"\n',
    "host/sim/src/sim_robot.cpp": '#include "app/link_server.hpp"\n#include "htetro_host/pose.hpp"\n',
    "host/sim/avr_sim/bench.cpp": '#include "htetro_host/runner.hpp"\n',
    "host/app/main.cpp": '#include "htetro_host/cli.hpp"\n',
    "tests/host/test_x.cpp": '#include "app/firmware.hpp"\n#include "fake_hal.hpp"\n#include "htetro_host/cli.hpp"\n',
}

# (file, line planted, rule the checker must name)
PLANTED = [
    ("common/include/htetro/bad_core.hpp", '#include "app/firmware.hpp"', "core-and-link"),
    ("common/include/htetro/link/bad_link.hpp", '#include "htetro_host/pose.hpp"', "core-and-link"),
    ("firmware/drivers/bad_driver.hpp", '#include "htetro_sim/plant.hpp"', "firmware"),
    ("firmware/app/bad_board.cpp", '#include "avr/avr_board.hpp"', "app"),
    ("firmware/app/bad_io.cpp", "#include <avr/io.h>", "app"),
    ("firmware/app/bad_fake.cpp", '#include "fake_hal.hpp"', "app"),
    ("host/link/src/bad_link.cpp", '#include "htetro_host/runner.hpp"', "host-rooms"),
    ("host/link/src/bad_sim.cpp", '#include "htetro_sim/sim_robot.hpp"', "host-rooms"),
    ("host/tracking/src/bad_tracking.cpp", '#include "htetro_host/cli.hpp"', "host-rooms"),
    ("host/sim/src/bad_sim.cpp", '#include "htetro_host/link_client.hpp"', "host-rooms"),
    ("host/sim/avr_sim/bad_harness.cpp", '#include "htetro_host/cli.hpp"', "host-rooms"),
    ("host/app/bad_main.cpp", '#include "htetro_host/runner.hpp"', "host-rooms"),
    ("host/link/src/bad_fw.cpp", '#include "drivers/crc16.hpp"', "host-firmware"),
]


def write(root, files):
    for rel, text in files.items():
        p = os.path.join(root, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        with open(p, "w") as f:
            f.write(text)


def run(checker, *args):
    r = subprocess.run([sys.executable, checker] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True)
    return r.returncode, r.stdout + r.stderr


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    checker = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory() as clean:
        write(clean, CLEAN)
        rc, out = run(checker, "--root", clean)
        if rc != 0:
            failures.append("clean tree: exit %d, expected 0:\n%s" % (rc, out))
    for rel, line, rule in PLANTED:
        with tempfile.TemporaryDirectory() as root:
            write(root, CLEAN)
            # The violation on line 3, behind a comment and a clean include.
            write(root, {rel: '// planted\n#include <stdint.h>\n%s\n' % line})
            rc, out = run(checker, "--root", root)
            expect = "%s:3: rule %s:" % (rel, rule)
            if rc != 1 or expect not in out:
                failures.append("%s (%s): exit %d, expected 1 and a line '%s ...':\n%s" % (rel, line, rc, expect, out))
            elif len([x for x in out.splitlines() if ": rule " in x]) != 1:
                failures.append("%s: expected exactly one broken rule:\n%s" % (rel, out))
    rc, out = run(checker, "--bogus")
    if rc != 2:
        failures.append("bad usage: exit %d, expected 2" % rc)
    for f in failures:
        print("FAIL " + f)
    if failures:
        return 1
    print("check_layers: a clean tree passes; %d planted violations each caught with file:line and rule"
          % len(PLANTED))
    return 0


if __name__ == "__main__":
    sys.exit(main())
