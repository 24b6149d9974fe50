# Copyright 2026 footstep_planner developers
# SPDX-License-Identifier: Apache-2.0
"""
Every source file names its copyright holder and its licence (package.xml's).

The ament_copyright wheel is not published for Jazzy on PyPI, so this checks what it
checks, in the SPDX form: a copyright line and the licence identifier in the file's head.
"""
import re
import xml.etree.ElementTree as ET

from lint_paths import python_files, ROOT
import pytest

HEAD_LINES = 5


def licence() -> str:
    """Return the licence package.xml declares."""
    return ET.parse(ROOT / 'package.xml').getroot().findtext('license').strip()


def missing(path, spdx: str) -> list:
    """Return what the head of ``path`` lacks (empty when it has both lines)."""
    head = path.read_text().split('\n')[:HEAD_LINES]
    out = []
    if not any(re.match(r'# Copyright \d{4} \S', line) for line in head):
        out.append('a copyright line')
    if f'# SPDX-License-Identifier: {spdx}' not in head:
        out.append(f'the licence line for {spdx}')
    return out


@pytest.mark.copyright
@pytest.mark.linter
def test_every_source_file_carries_the_copyright_and_licence():
    spdx = licence()
    bad = {str(p.relative_to(ROOT)): m for p in python_files() if (m := missing(p, spdx))}
    assert not bad, bad


def test_the_check_sees_a_file_without_a_header(tmp_path):
    bare = tmp_path / 'bare.py'
    bare.write_text('"""No header."""\n')
    assert missing(bare, 'Apache-2.0') == ['a copyright line', 'the licence line for Apache-2.0']
