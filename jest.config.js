/** Jest runs the pure modules (math, calibration, storage, item fit logic) in Node, in ESM mode:
 * three's CommonJS entry breaks jest's CommonJS mode (see ../shared/TOOLCHAIN.md). */
export default {
  testEnvironment: 'node',
  roots: ['<rootDir>/test/unit'],
  extensionsToTreatAsEsm: ['.ts'],
  moduleNameMapper: { '^(\\.{1,2}/.*)\\.js$': '$1' },
  transform: {
    '^.+\\.ts$': ['ts-jest', { useESM: true, tsconfig: 'tsconfig.test.json', diagnostics: { warnOnly: false } }],
  },
  testTimeout: 60000,
};
