// OpenGL 3.3 core entry points: no loader on Linux (glvnd's libOpenGL exports them all).
#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
