from fkmujoco.cli import main

raise SystemExit(main())
