/** Frame sources over DOM media elements: the live camera, a video file, a still image. */
import { TryOnError } from '../core/errors.js';
import type { FrameSource } from '../session/session.js';

/** How many frames of a still image are tracked: enough for the filters and the scale median to settle. */
const STILL_FRAMES = 15;

export class ImageSource implements FrameSource {
  readonly kind = 'image' as const;
  /** Frames of the still that are tracked each time (see `refresh`). */
  readonly stillFrames = STILL_FRAMES;
  private frames = 0;
  private reported = false;
  constructor(private readonly image: HTMLImageElement) {}
  /**
   * Called after each tracked frame: true once the last of the still's frames has been tracked (once per
   * `refresh`). Frames are tracked one at a time, so the result of the last grab is the last to arrive.
   */
  takeCompleted(): boolean {
    if (this.reported || this.frames < STILL_FRAMES) return false;
    this.reported = true;
    return true;
  }
  size() {
    return this.image.naturalWidth > 0 ? { width: this.image.naturalWidth, height: this.image.naturalHeight } : null;
  }
  grab(): Promise<ImageBitmap> | null {
    if (!this.size() || this.frames >= STILL_FRAMES) return null;
    this.frames++;
    return createImageBitmap(this.image);
  }
  /** Tracks the still again (after a size change or calibration the item must be re-placed). */
  refresh(): void {
    this.frames = 0;
    this.reported = false;
  }
}

export class VideoSource implements FrameSource {
  private lastTime = -1;
  constructor(readonly kind: 'camera' | 'video', private readonly video: HTMLVideoElement) {}
  size() {
    return this.video.videoWidth > 0 ? { width: this.video.videoWidth, height: this.video.videoHeight } : null;
  }
  grab(): Promise<ImageBitmap> | null {
    const v = this.video;
    if (v.readyState < 2 || v.videoWidth === 0) return null;
    // A paused file keeps its last frame: track it a few times, then rest.
    if (v.currentTime === this.lastTime && (this.kind === 'video' || v.paused)) return null;
    this.lastTime = v.currentTime;
    return createImageBitmap(v);
  }
  refresh(): void {
    this.lastTime = -1;
  }
}

export interface CameraRequest {
  facing: 'user' | 'environment';
  deviceId?: string;
}

/** Opens the camera, mapping the browser's errors to stable codes. */
export async function openCamera(request: CameraRequest): Promise<MediaStream> {
  const media = (globalThis.navigator as Navigator | undefined)?.mediaDevices;
  if (!media?.getUserMedia) {
    throw new TryOnError('camera-unavailable', 'This browser gives no camera access here (it needs HTTPS or localhost). Use photo mode: set the src attribute to an image or video.');
  }
  const video: MediaTrackConstraints = request.deviceId
    ? { deviceId: { exact: request.deviceId }, width: { ideal: 1280 }, height: { ideal: 720 } }
    : { facingMode: request.facing, width: { ideal: 1280 }, height: { ideal: 720 } };
  try {
    return await media.getUserMedia({ video, audio: false });
  } catch (error) {
    const name = (error as DOMException)?.name;
    if (name === 'NotAllowedError' || name === 'SecurityError' || name === 'PermissionDeniedError') {
      throw new TryOnError('camera-denied', 'Camera access was denied. Allow the camera in the browser\'s site settings, or try on with a photo instead.', { cause: error });
    }
    throw new TryOnError('camera-unavailable', `No usable camera (${name || 'unknown error'}): it may be missing or in use by another application. Try on with a photo instead.`, { cause: error });
  }
}

export function isVideoUrl(url: string): boolean {
  return /\.(mp4|webm|ogv|ogg|mov|m4v)(\?|#|$)/i.test(url);
}
