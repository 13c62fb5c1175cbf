"""zoopraxis: bring animals in pictures to life.

The still-picture pipeline of Xu et al. (SIGGRAPH Asia 2008) and the image-sequence-to-3D
pipeline of Panagiotakis and Tziritas, on NumPy arrays.

Conventions: points are ``(N, 2)`` float64 ``(x, y)`` pixels with the origin at the centre of
the top-left pixel and y pointing down; images are indexed ``[row, col]``.
"""

__version__ = "0.1.0"
