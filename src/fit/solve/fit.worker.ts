/**
 * The fit's Web Worker (no DOM): `new Worker(new URL('./fit.worker.ts', import.meta.url), { type: 'module' })`,
 * then post {@link FitWorkerRequest}s; replies are {@link FitWorkerReply}s. The model and the
 * kinematics module come from the page's own origin.
 */
import { Kinematics } from '../../kinematics/Kinematics';
import { loadModel } from '../../model/loadModel';
import { FitWorkerHost, type FitWorkerReply, type FitWorkerRequest } from './FitWorkerHost';

interface WorkerScope {
  postMessage(message: FitWorkerReply): void;
  addEventListener(type: 'message', listener: (event: MessageEvent<FitWorkerRequest>) => void): void;
}

const scope = globalThis as unknown as WorkerScope;
const host = new FitWorkerHost(
  (reply) => scope.postMessage(reply),
  async (modelUrl) => {
    const [kinematics, model] = await Promise.all([Kinematics.load(), loadModel(new URL(modelUrl, location.href))]);
    return { kinematics, model };
  },
);
scope.addEventListener('message', (event) => {
  void host.handle(event.data);
});
