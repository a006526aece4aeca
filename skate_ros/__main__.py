"""``python3 -m skate_ros``: the ``skate`` command."""

import sys

from skate_ros.app.cli import main

sys.exit(main())
