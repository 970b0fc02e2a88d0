"""ament_python package flexgait_common (built by colcon; see ros2_ws/setup.sh)."""
import glob

from setuptools import find_packages, setup

PACKAGE = "flexgait_common"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["config/*.yaml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/config", glob.glob(PACKAGE + "/config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="flexgait maintainers",
    maintainer_email="maintainers@flexgait.org",
    description="What the flexgait body and nervous system share (layouts, delay lines, compiled-kernel helpers, "
                "CDR) and, apart in flexgait_common.ros, the node base class, QoS and message codecs.",
    license="Apache-2.0",
)
