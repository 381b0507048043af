// Compiled into each layer's link check (cmake/layers.cmake): the objects
// that matter come from the layer's library; this file only gives the
// shared library a source of its own.
