// Deliberately bad object: the symbol check must reject the library built from it
// (double arithmetic, int/float conversions, heap, operator new). Never linked into anything.
#include <cstdlib>

double bad_double(double a, double b) { return a * b + a / b; }
float bad_float(int i) { return static_cast<float>(i) * 0.5f; }
int bad_convert(double d) { return static_cast<int>(d); }
void* bad_heap(unsigned n) { return std::malloc(n); }
int* bad_new() { return new int(3); }
