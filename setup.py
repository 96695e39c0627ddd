"""hier-composer: hierarchical RL for MuJoCo locomotion on dm_control Composer."""

import setuptools

setuptools.setup(
    name='hier-composer',
    version='0.1.0',
    description='Hierarchical reinforcement learning for HalfCheetah locomotion '
                'on dm_control Composer and PyTorch',
    long_description=open('README.md').read(),
    long_description_content_type='text/markdown',
    python_requires='>=3.10',
    packages=setuptools.find_packages(include=['hier_composer*', 'agents*', 'launch*']),
    install_requires=[
        'dm-control>=1.0.20,<2',
        'mujoco>=3.1,<5',
        'torch>=2.2,<3',
        'absl-py>=1.4',
        'ml-collections>=0.1.1',
        'dm-env>=1.6',
        'numpy>=1.24',
        'pillow>=9',
    ],
    extras_require={
        'test': ['pytest>=7', 'pytest-xdist>=3', 'matplotlib>=3.7', 'gymnasium>=1.0', 'shimmy>=2.0',
                 'imageio>=2', 'stable-baselines3>=2.3'],
        # Gymnasium ids for every task (hier_composer/gymnasium_envs.py);
        # imageio: Gymnasium's MuJoCo renderer, which shimmy imports.
        'gym': ['gymnasium>=1.0', 'shimmy>=2.0', 'imageio>=2'],
        'plot': ['matplotlib>=3.7'],
        'sweep': ['ray>=2.9', 'matplotlib>=3.7', 'scipy>=1.10'],
    },
)
