"""ament_python package flexgait_bringup (built by colcon; see ros2_ws/setup.sh)."""
import glob
import os

from setuptools import find_packages, setup

PACKAGE = "flexgait_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["models/*.yaml", "config/*.yaml", "config/parameter_sets/*.yaml",
                            "config/parameter_sets/*.csv", "config/parameter_sets/retired/*", "data/*",
                            "live/*.html", "live/*.json"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", glob.glob(PACKAGE + "/config/*.yaml")),
        ("share/" + PACKAGE + "/config/parameter_sets",
         [f for f in glob.glob(PACKAGE + "/config/parameter_sets/*") if os.path.isfile(f)]),
        ("share/" + PACKAGE + "/config/parameter_sets/retired", glob.glob(PACKAGE + "/config/parameter_sets/retired/*")),
        ("share/" + PACKAGE + "/models", glob.glob(PACKAGE + "/models/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="flexgait maintainers",
    maintainer_email="maintainers@flexgait.org",
    description="flexgait bringup: the flexgait CLI, graph launcher, recorder, experiments and optimizer.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["flexgait = flexgait_bringup.cli:main", "recorder = flexgait_bringup.recorder_node:main",
                                      "live = flexgait_bringup.live.bridge_node:main"]},
)
