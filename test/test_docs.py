"""The README and docs/: their links resolve, their figures carry commands, no ../shared."""

from pathlib import Path
import re

import pytest

ROOT = Path(__file__).resolve().parent.parent
PAGES = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
#: Files that still refer to ../shared/, each to be fixed by its owner (issue 12).
KNOWN_SHARED_REFERENCES = set()


def _links(page: Path):
    """Yield (target, anchor) of every relative link and image in a Markdown page."""
    for m in re.finditer(r'\]\(([^)\s]+)\)', page.read_text(encoding='utf-8')):
        target = m.group(1)
        if re.match(r'[a-z]+:', target) or target.startswith('#'):
            continue
        path, _, anchor = target.partition('#')
        yield path, anchor


@pytest.mark.parametrize('page', PAGES, ids=[p.name for p in PAGES])
def test_relative_links_and_images_resolve(page):
    """Every relative link or image of the page names a file of the repository."""
    for path, anchor in _links(page):
        assert (page.parent / path).exists(), f'{page.name}: {path} does not exist'
        if path.endswith('RESULTS.md') and anchor:
            text = (page.parent / path).read_text(encoding='utf-8')
            assert f'<!-- results:{anchor} -->' in text, f'{page.name}: no section {anchor}'


@pytest.mark.parametrize('page', PAGES, ids=[p.name for p in PAGES])
def test_every_picture_carries_its_command(page):
    """Each image is followed, within three lines, by the command that makes it."""
    lines = page.read_text(encoding='utf-8').splitlines()
    for k, line in enumerate(lines):
        if line.startswith('!['):
            after = ' '.join(lines[k + 1:k + 4])
            assert re.search(r'`(skate|python3) [^`]+`', after), f'{page.name}:{k + 1}'


def test_readme_figures_come_from_bench_results():
    """Each command of the README's figures table is one of bench/RESULTS.md's commands."""
    readme = (ROOT / 'README.md').read_text(encoding='utf-8')
    table = readme.split('## Figures', 1)[1].split('\n## ', 1)[0]
    results = (ROOT / 'bench' / 'RESULTS.md').read_text(encoding='utf-8')
    commands = re.findall(r'\(bench/RESULTS\.md#[a-z0-9_-]+\): `(python3 bench/[^`]+)` \|$',
                          table, re.M)
    assert len(commands) >= 3
    for command in commands:
        assert f'    {command}' in results, command
    assert 'bench/RESULTS.md' in table


def test_no_file_refers_users_to_the_shared_folder():
    """A clone has no ../shared/: the README, docs/ and the package must not point there."""
    offenders = set()
    for folder in ('skate_ros', 'docs', 'config', 'urdf', 'launch'):
        for path in (ROOT / folder).rglob('*'):
            if path.is_file() and path.suffix in ('.py', '.md', '.yaml', '.urdf', '.xml'):
                if '../shared' in path.read_text(encoding='utf-8', errors='replace'):
                    offenders.add(str(path.relative_to(ROOT)))
    for name in ('README.md', 'package.xml', 'setup.py'):
        if '../shared' in (ROOT / name).read_text(encoding='utf-8'):
            offenders.add(name)
    assert offenders - KNOWN_SHARED_REFERENCES == set()
