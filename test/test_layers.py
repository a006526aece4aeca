"""
The package's folders are layers: no import runs back up a layer, and no import circle.

From the top down; a folder imports only folders of the layers below its own, never one
beside it (the nodes do not know the in-process run, the simulation knows neither the gait
nor the targets). Every import counts: at the top of a module, inside a function, or for
typing only. ``skate_ros/__main__.py`` alone stands above them all.
"""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / 'skate_ros'
LAYERS = (('app',), ('tune',), ('nodes', 'run'), ('eq17', 'ros_io'), ('sim', 'gait', 'drive'),
          ('robot',))
LAYER = {folder: depth for depth, folders in enumerate(LAYERS) for folder in folders}


def _modules():
    """Return {dotted name: path} of every module of the package."""
    found = {}
    for path in sorted(PACKAGE.rglob('*.py')):
        parts = path.relative_to(PACKAGE.parent).with_suffix('').parts
        found['.'.join(parts[:-1] if parts[-1] == '__init__' else parts)] = path
    return found


def _imports(name, path, modules):
    """Yield the package's modules that the module ``name`` imports."""
    package = name if path.name == '__init__.py' else name.rpartition('.')[0]
    for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                up = package.split('.')[:len(package.split('.')) - node.level + 1]
                base = '.'.join(up + ([node.module] if node.module else []))
            targets = [f'{base}.{alias.name}' if f'{base}.{alias.name}' in modules else base
                       for alias in node.names]
        else:
            continue
        for target in targets:
            while target not in modules and '.' in target:
                target = target.rpartition('.')[0]
            if target in modules and target not in (name, 'skate_ros'):
                yield target


def _graph():
    modules = _modules()
    return {name: set(_imports(name, path, modules)) for name, path in modules.items()}


def _folder(name):
    """Return the folder of skate_ros/ that holds the module ``name``, or None."""
    parts = name.split('.')
    return parts[1] if len(parts) > 1 and (PACKAGE / parts[1]).is_dir() else None


def test_every_module_is_in_a_layer():
    """Only __init__.py and __main__.py stand in skate_ros/ itself; every folder has a layer."""
    flat = sorted(n for n in _graph() if _folder(n) is None
                  and n not in ('skate_ros', 'skate_ros.__main__'))
    assert flat == [], f'modules outside the layers (put each in a folder of LAYERS): {flat}'
    folders = {p.name for p in PACKAGE.iterdir() if (p / '__init__.py').is_file()}
    assert folders == set(LAYER), 'folders without a layer, or layers without a folder'


def test_no_import_runs_up_or_beside():
    """Each import goes from a folder to one of a lower layer, or stays in its folder."""
    wrong = []
    for name, targets in _graph().items():
        for target in targets:
            mine, theirs = _folder(name), _folder(target)
            if name == 'skate_ros.__main__' or mine == theirs:
                continue
            if mine is None or theirs is None or LAYER[mine] >= LAYER[theirs]:
                wrong.append(f'{name} -> {target}')
    assert wrong == [], 'imports that run up a layer or across one:\n' + '\n'.join(sorted(wrong))


def test_no_modules_import_in_a_circle():
    """No module reaches itself through the package's imports."""
    graph = _graph()
    done, path, circles = set(), [], []

    def visit(name):
        path.append(name)
        for target in sorted(graph[name]):
            if target in path:
                circles.append(' -> '.join(path[path.index(target):] + [target]))
            elif target not in done:
                visit(target)
        path.pop()
        done.add(name)

    for name in sorted(graph):
        if name not in done:
            visit(name)
    assert circles == [], 'import circles:\n' + '\n'.join(circles)
