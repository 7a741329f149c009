/* Small fixed-size linear algebra: 3-vectors, 3x3 matrices, and the n x m
 * matrices of the kinematic equations (n, m <= 4). Row-major arrays. */
#ifndef LINALG_H
#define LINALG_H

#include <stdbool.h>

/* M_PI is POSIX, not ISO C */
#define PI 3.14159265358979323846

/* A matrix passed read-only: before C23, ISO C does not convert double (*)[3]
 * to const double (*)[3] by itself. */
static inline const double (*mat3_const(double m[3][3]))[3]
{
    return (const double (*)[3])m;
}

static inline double vec3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void vec3_cross(const double a[3], const double b[3], double out[3])
{
    const double x = a[1] * b[2] - a[2] * b[1];
    const double y = a[2] * b[0] - a[0] * b[2];
    const double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline void mat3_mul_vec(const double m[3][3], const double v[3], double out[3])
{
    const double x = m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2];
    const double y = m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2];
    const double z = m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

/* [v x], the skew matrix with [v x] w = v x w */
static inline void mat3_skew(const double v[3], double out[3][3])
{
    out[0][0] = 0.0;   out[0][1] = -v[2]; out[0][2] = v[1];
    out[1][0] = v[2];  out[1][1] = 0.0;   out[1][2] = -v[0];
    out[2][0] = -v[1]; out[2][1] = v[0];  out[2][2] = 0.0;
}

/* out = a (rows x inner) * b (inner x cols); out must not alias a or b */
void matrix_multiply(int rows, int inner, int cols, const double *a, const double *b, double *out);

/* out = m (rows x cols) * v; inline: it runs in every right-hand side */
static inline void matrix_mul_vec(int rows, int cols, const double *m, const double *v, double *out)
{
    for (int i = 0; i < rows; i++) {
        double sum = 0.0;
        for (int j = 0; j < cols; j++) {
            sum += m[i * cols + j] * v[j];
        }
        out[i] = sum;
    }
}

/* Inverse of a symmetric positive definite 3x3 matrix through its Cholesky
 * factor; false when the matrix is not positive definite. */
bool mat3_spd_inverse(const double m[3][3], double inverse[3][3]);

#endif
