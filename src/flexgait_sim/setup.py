"""ament_python package flexgait_sim (built by colcon; see ros2_ws/setup.sh)."""
import glob

from setuptools import find_packages, setup

PACKAGE = "flexgait_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["models/*.yaml", "config/*.yaml", "data/*"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", glob.glob(PACKAGE + "/config/*.yaml")),
        ("share/" + PACKAGE + "/models", glob.glob(PACKAGE + "/models/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="flexgait maintainers",
    maintainer_email="maintainers@flexgait.org",
    description="The flexgait plant: a 14-DoF MuJoCo body with 22 Hill-type muscle-tendon units, its sensors, and the plant node.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["plant = flexgait_sim.plant_node:main"]},
)
