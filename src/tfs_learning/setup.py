from setuptools import find_packages, setup

PACKAGE = "tfs_learning"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    package_data={PACKAGE: ["**/*.yaml", "**/*.xml", "policies/*.npz", "policies/*/*.npz"]},
    include_package_data=True,
    install_requires=["setuptools"],
    zip_safe=False,
    description="CMAC Q-learning agents for stride frequency and frontal balance.",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "tfs_balance_agent = tfs_learning.balance_agent_node:main",
            "tfs_stride_agent = tfs_learning.stride_agent_node:main",
        ],
    },
)
