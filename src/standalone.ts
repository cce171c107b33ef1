/**
 * The self-contained build for a plain <script type="module"> tag: three and every built-in item inside,
 * elements registered. dist/truesize-tryon.standalone.js with dist/tracking-worker.js beside it.
 */
export * from './index.js';
import './define.js';
