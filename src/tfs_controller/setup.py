from setuptools import find_packages, setup

PACKAGE = "tfs_controller"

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
    description="Reaction-torque walking controller, standing controller and high-level supervisor.",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "tfs_controller = tfs_controller.controller_node:main",
            "tfs_supervisor = tfs_controller.supervisor_node:main",
            "tfs_composed = tfs_controller.composed_node:main",
        ],
    },
)
