#pragma once
// OpenGL 3.3 core declarations. The functions come from libglvnd's
// libOpenGL, which dispatches to whichever driver owns the current EGL
// context, so no loader is needed.

#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>
