"""``python3 -m skate_ros``: the ``skate`` command."""

import sys

from skate_ros.cli import main

sys.exit(main())
