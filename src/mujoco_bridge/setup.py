from setuptools import find_packages, setup

PACKAGE = "mujoco_bridge"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    package_data={PACKAGE: ["**/*.yaml", "**/*.xml"]},
    include_package_data=True,
    install_requires=["setuptools"],
    zip_safe=False,
    description="MuJoCo simulation bridge, run recorder, bag tools, launcher and the tfs CLI.",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "mujoco_bridge = mujoco_bridge.bridge_node:main",
            "recorder = mujoco_bridge.recorder_node:main",
            "scenario_player = mujoco_bridge.scenario_player_node:main",
            "tfs = mujoco_bridge.cli.main:main"
        ],
    },
)
